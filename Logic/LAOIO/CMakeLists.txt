# ITK (GDCM) readers and writers, parameter/preset files. Depends on Core only.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKGDCM ITKIOGDCM ITKIONRRD ITKIOMeta ITKIONIFTI
  ITKIOPNG ITKImageFunction)
include(${ITK_USE_FILE})
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED) # the light NRRD's gzip stream, written slab by slab

add_library(LAOIO STATIC
  DicomSeriesScan.cxx    # series discovery, header scan, sorting, regularity checks
  DicomSeriesReader.cxx  # series choice, pixel reading, HU conversion
  DicomResample.cxx      # irregular stacks onto a regular grid
  VolumeIO.cxx           # ITK files, light volumes, PNG, atomic writes
  VolumeSources.cxx      # raw NRRD / MetaImage read slab by slab
  Presets.cxx            # LAO JSON presets/parameters, Slicer presets.xml and .vp
  LibraryMessages.cxx    # ITK/Teem/GDCM reports as one line (the whole text for --verbose)
)
target_include_directories(LAOIO PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(LAOIO PUBLIC LAOCore PRIVATE ${ITK_LIBRARIES} nlohmann_json::nlohmann_json pugixml::pugixml ZLIB::ZLIB)
# Built-in presets are found beside an installed binary, else in the source tree.
target_compile_definitions(LAOIO PRIVATE LAO_SOURCE_PRESETS_DIR="${LAO_RESOURCES_DIR}/Presets")
