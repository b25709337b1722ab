# Tests of the plugin (ctest label paraview), driven from C++ against ParaView's own libraries: no ParaView
# Python is needed (python3-paraview conflicts with the VTK development package the main build uses).
find_package(MPI REQUIRED COMPONENTS C)
add_executable(LAOParaViewDistributed LAOParaViewDistributed.cxx)
target_link_libraries(LAOParaViewDistributed PRIVATE LAOParaViewFilters LAOCore ParaView::VTKExtensionsCore
  VTK::ParallelMPI VTK::IOImage VTK::CommonSystem)
target_include_directories(LAOParaViewDistributed PRIVATE ${LAO_ROOT}/Logic ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/Plugin/Filters)

# OpenMPI: loopback TCP (its shared-memory transport hangs in containers) and root allowed (CI runs as root).
set(mpi_env OMPI_MCA_btl=self,tcp OMPI_MCA_btl_tcp_if_include=lo OMPI_ALLOW_RUN_AS_ROOT=1
  OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
function(lao_mpi_test name ranks)
  add_test(NAME ${name} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks}
    $<TARGET_FILE:LAOParaViewDistributed> ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS paraview ENVIRONMENT "${mpi_env}" TIMEOUT 300)
endfunction()
# Each test writes its own phantom (tests run in parallel).
set(dir ${CMAKE_CURRENT_BINARY_DIR})
lao_mpi_test(ParaView.Distributed1RankEqualsOneProcess 1 --input ${dir}/p1.nrrd --phantom 96)
lao_mpi_test(ParaView.Distributed2RanksEqualOneProcess 2 --input ${dir}/p2.nrrd --phantom 96)
lao_mpi_test(ParaView.Distributed4RanksEqualOneProcess 4 --input ${dir}/p4.nrrd --phantom 96)
lao_mpi_test(ParaView.Distributed2RanksWithoutHaloShowSeams 2 --input ${dir}/p2s.nrrd --phantom 96 --no-halo
  --expect-seams)

# Against `lao compute` (an independent front end of the same engine) on the same file, with the same main TF
# and the LAO defaults on both sides: ct-bone's main TF alone, its LAO and settings sections removed.
set(LAO_CLI "" CACHE FILEPATH "The main build's lao executable (the reference light); empty: those tests skip")
file(READ ${LAO_RESOURCES_DIR}/Presets/ct-bone.json preset)
string(JSON preset REMOVE "${preset}" lao)
string(JSON preset REMOVE "${preset}" settings)
file(WRITE ${dir}/ct-bone-main-tf.json "${preset}")
set(tf ${dir}/ct-bone-main-tf.json)
function(lao_reference_test name ranks input)
  if(NOT EXISTS "${LAO_CLI}")
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "skipped: LAO_CLI (the main build's lao) is not set")
    set_tests_properties(${name} PROPERTIES LABELS paraview SKIP_REGULAR_EXPRESSION "skipped:")
    return()
  endif()
  set(light ${dir}/${name}-light.mha)
  add_test(NAME ${name}.Reference COMMAND ${LAO_CLI} compute ${input} -o ${light} --preset ${tf}
    --backend cpu --lod full --slice-subdivision 1)
  set_tests_properties(${name}.Reference PROPERTIES FIXTURES_SETUP ${name} LABELS paraview)
  lao_mpi_test(${name} ${ranks} --input ${input} --reference ${light} --preset ${tf})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${name})
endfunction()
if(EXISTS "${LAO_CLI}")
  add_test(NAME ParaView.Phantom COMMAND ${LAO_CLI} phantom --size 96 -o ${dir}/phantom-96.nrrd)
  set_tests_properties(ParaView.Phantom PROPERTIES FIXTURES_SETUP phantom LABELS paraview)
endif()
lao_reference_test(ParaView.LightEqualsLaoCompute 1 ${dir}/phantom-96.nrrd)
lao_reference_test(ParaView.LightOn2RanksEqualsLaoCompute 2 ${dir}/phantom-96.nrrd)
# The 64-slice head CT (DICOM), as `lao convert` writes it for ParaView (the file's grid).
set(LAO_SHARED_DATA "${LAO_ROOT}/../shared/data" CACHE PATH "Shared CT data folder")
set(head_ct ${LAO_SHARED_DATA}/ct/slicer_ctheadaxial_64)
if(EXISTS "${LAO_CLI}" AND IS_DIRECTORY ${head_ct})
  add_test(NAME ParaView.HeadCT COMMAND ${LAO_CLI} convert ${head_ct} -o ${dir}/head-ct.nrrd --slice-subdivision 1)
  set_tests_properties(ParaView.HeadCT PROPERTIES FIXTURES_SETUP head LABELS paraview)
  lao_reference_test(ParaView.HeadCTLightOn2RanksEqualsLaoCompute 2 ${dir}/head-ct.nrrd)
  set_tests_properties(ParaView.HeadCTLightOn2RanksEqualsLaoCompute.Reference PROPERTIES FIXTURES_REQUIRED head)
else()
  add_test(NAME ParaView.HeadCTLightOn2RanksEqualsLaoCompute COMMAND ${CMAKE_COMMAND} -E echo
    "skipped: the head CT (${head_ct}) or LAO_CLI is absent")
  set_tests_properties(ParaView.HeadCTLightOn2RanksEqualsLaoCompute PROPERTIES LABELS paraview
    SKIP_REGULAR_EXPRESSION "skipped:")
endif()
foreach(t ParaView.LightEqualsLaoCompute.Reference ParaView.LightOn2RanksEqualsLaoCompute.Reference)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES FIXTURES_REQUIRED phantom)
  endif()
endforeach()

# The plugin as ParaView itself loads it (its plugin loader, a builtin session of the server manager), and
# LAO Light's settings through a saved and reloaded state (.pvsm). No views, so no display is needed. An
# empty PV_PLUGIN_PATH: ParaView autoloads the plugins found there, and the test checks LAOLight is undefined
# before it loads the plugin itself.
add_executable(LAOParaViewPluginState LAOParaViewPluginState.cxx)
target_link_libraries(LAOParaViewPluginState PRIVATE ParaView::RemotingApplication
  ParaView::RemotingServerManager ParaView::RemotingCore ParaView::RemotingClientServerStream VTK::CommonCore
  VTK::CommonDataModel)
add_dependencies(LAOParaViewPluginState LAOParaView) # loaded at run time, not linked
add_test(NAME ParaView.PluginLoadsAndItsStateRoundTrips COMMAND LAOParaViewPluginState
  $<TARGET_FILE:LAOParaView> ${dir}/plugin-state.pvsm)
set_tests_properties(ParaView.PluginLoadsAndItsStateRoundTrips PROPERTIES LABELS paraview TIMEOUT 300
  ENVIRONMENT PV_PLUGIN_PATH=)

# The LAO-shaded volume drawn on N ranks (each its piece, lit by the filter with its halo) and composited by
# ParaView's IceT, against one process drawing the whole volume (PSNR), and the light's darkening of the
# view into the skull. Needs an X server: xvfb-run, one display for all ranks.
find_program(XVFB_RUN xvfb-run)
set(with_display ${CMAKE_CURRENT_SOURCE_DIR}/with-display.sh) # $DISPLAY, else an xvfb-run of its own
if(TARGET LAOParaViewRendering AND XVFB_RUN)
  add_executable(LAOParaViewComposite LAOParaViewComposite.cxx)
  target_include_directories(LAOParaViewComposite PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/Plugin/Filters)
  target_link_libraries(LAOParaViewComposite PRIVATE LAOParaViewRendering LAOParaViewFilters LAOPresets LAOCore
    ParaView::RemotingViews VTK::ParallelMPI VTK::RenderingParallel VTK::IOImage VTK::CommonSystem)
  vtk_module_autoinit(TARGETS LAOParaViewComposite MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  foreach(ranks 2 4)
    set(name ParaView.CompositedImage${ranks}RanksMatchesOneRank)
    add_test(NAME ${name} COMMAND ${with_display} ${MPIEXEC_EXECUTABLE}
      ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:LAOParaViewComposite> --input ${dir}/pc${ranks}.nrrd
      --phantom 96 --output ${dir}/composite-${ranks}ranks)
    set_tests_properties(${name} PROPERTIES LABELS paraview ENVIRONMENT "${mpi_env}" TIMEOUT 400)
  endforeach()
else()
  foreach(ranks 2 4)
    add_test(NAME ParaView.CompositedImage${ranks}RanksMatchesOneRank COMMAND ${CMAKE_COMMAND} -E echo
      "skipped: X11 (the LAO rendering library) or xvfb-run is absent")
    set_tests_properties(ParaView.CompositedImage${ranks}RanksMatchesOneRank PROPERTIES LABELS paraview
      SKIP_REGULAR_EXPRESSION "skipped:")
  endforeach()
endif()

# The LAO Volume representation in ParaView's own render view (a builtin session, the plugin loaded by
# ParaView's loader): the phantom through LAO Light shown as "LAO Volume", rendered and saved, and the light
# darkens the orbits against the representation's light forced to 1. Needs an X server: xvfb-run.
if(TARGET LAOParaViewRendering AND XVFB_RUN)
  add_executable(LAOParaViewRepresentation LAOParaViewRepresentation.cxx)
  target_include_directories(LAOParaViewRepresentation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${LAO_ROOT}/Logic)
  target_link_libraries(LAOParaViewRepresentation PRIVATE LAOPresets LAOCore ParaView::RemotingApplication
    ParaView::RemotingViews ParaView::RemotingServerManager ParaView::RemotingCore VTK::IOImage
    VTK::RenderingCore VTK::CommonDataModel VTK::CommonCore)
  add_dependencies(LAOParaViewRepresentation LAOParaView) # loaded at run time, not linked
  add_test(NAME ParaView.LAOVolumeRepresentationDrawsTheLight COMMAND ${with_display}
    $<TARGET_FILE:LAOParaViewRepresentation> $<TARGET_FILE:LAOParaView> ${dir}/prep.nrrd
    ${dir}/lao-volume-representation)
  set_tests_properties(ParaView.LAOVolumeRepresentationDrawsTheLight PROPERTIES LABELS paraview TIMEOUT 400
    ENVIRONMENT PV_PLUGIN_PATH=)
  # The same as a client of `mpiexec -n 2 pvserver` (the GUI's route to a cluster): the server's two ranks
  # light and draw their pieces, IceT composites them and the client receives the image.
  add_test(NAME ParaView.LAOVolumeRepresentationOn2RankPvserver COMMAND ${with_display}
    ${CMAKE_CURRENT_SOURCE_DIR}/with-pvserver.sh 2 $<TARGET_FILE:LAOParaViewRepresentation>
    $<TARGET_FILE:LAOParaView> ${dir}/prep-server.nrrd ${dir}/lao-volume-pvserver)
  set_tests_properties(ParaView.LAOVolumeRepresentationOn2RankPvserver PROPERTIES LABELS paraview TIMEOUT 400
    ENVIRONMENT "${mpi_env};PV_PLUGIN_PATH=" PASS_REGULAR_EXPRESSION "\nPASS\n")
else()
  foreach(t ParaView.LAOVolumeRepresentationDrawsTheLight ParaView.LAOVolumeRepresentationOn2RankPvserver)
    add_test(NAME ${t} COMMAND ${CMAKE_COMMAND} -E echo "skipped: X11 (the LAO rendering library) or xvfb-run is absent")
    set_tests_properties(${t} PROPERTIES LABELS paraview SKIP_REGULAR_EXPRESSION "skipped:")
  endforeach()
endif()

# The pvbatch scripts (Testing/ParaView) as a user runs them: `mpiexec -np N pvbatch --mpi lao_render.py`,
# with ParaView's Python modules from python3-paraview unpacked beside, not installed
# (LAO_PARAVIEW_PYTHONPATH, scripts/bootstrap-paraview: installing it would remove the main build's VTK).
# The phantom on 1, 2 and 4 ranks, cut by a clip plane (x >= 0: `lao phantom` centres it on the origin) and
# seen from 35 degrees above so the pieces (z slabs) overlap on screen: the ranks' images, composited by
# ParaView's IceT, against the one-rank image; the same on 2 ranks without the halo shows its seam; the
# image with the light forced to 1 differs (so the comparison can fail).
set(LAO_PARAVIEW_PYTHONPATH "" CACHE PATH "ParaView's Python modules (an unpacked python3-paraview's dist-packages; empty: pvbatch's own)")
find_program(PVBATCH pvbatch)
set(pvbatch_env ${mpi_env} PV_PLUGIN_PATH=)
if(LAO_PARAVIEW_PYTHONPATH)
  list(APPEND pvbatch_env PYTHONPATH=${LAO_PARAVIEW_PYTHONPATH})
endif()
set(pvbatch_ok FALSE)
if(PVBATCH AND XVFB_RUN AND TARGET LAOParaViewRendering AND EXISTS "${LAO_CLI}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${pvbatch_env} ${PVBATCH} -c "import paraview.simple"
    RESULT_VARIABLE pvbatch_rc OUTPUT_QUIET ERROR_VARIABLE pvbatch_err)
  if(pvbatch_rc EQUAL 0)
    set(pvbatch_ok TRUE)
  else()
    set(pvbatch_why "pvbatch cannot import paraview.simple (LAO_PARAVIEW_PYTHONPATH='${LAO_PARAVIEW_PYTHONPATH}')")
  endif()
else()
  set(pvbatch_why "pvbatch, xvfb-run, X11 or LAO_CLI (the phantom) is absent")
endif()
set(pvbatch_tests 1Rank 2Ranks 4Ranks 1RankWithoutLAO 2RanksWithoutHalo 2RanksMatch1Rank 4RanksMatch1Rank
  2RanksWithoutHaloShowSeams LightChangesTheImage RefusesAMissingInput)
if(pvbatch_ok)
  set(scripts ${LAO_ROOT}/Testing/ParaView)
  function(lao_pvbatch_render name ranks image)
    add_test(NAME ParaView.Pvbatch.${name} COMMAND ${with_display}
      ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${PVBATCH} --mpi ${scripts}/lao_render.py
      ${dir}/phantom-96.nrrd ${dir}/${image} --plugin $<TARGET_FILE:LAOParaView> --clip 0 0 0 1 0 0
      --elevation 35 --expect-ranks ${ranks} ${ARGN})
    set_tests_properties(ParaView.Pvbatch.${name} PROPERTIES LABELS paraview ENVIRONMENT "${pvbatch_env}"
      TIMEOUT 400 FIXTURES_REQUIRED phantom FIXTURES_SETUP pvbatch-${name} PASS_REGULAR_EXPRESSION "wrote")
  endfunction()
  lao_pvbatch_render(1Rank 1 pvbatch-1rank.png)
  lao_pvbatch_render(2Ranks 2 pvbatch-2ranks.png)
  lao_pvbatch_render(4Ranks 4 pvbatch-4ranks.png)
  lao_pvbatch_render(1RankWithoutLAO 1 pvbatch-1rank-light1.png --no-lao)
  lao_pvbatch_render(2RanksWithoutHalo 2 pvbatch-2ranks-nohalo.png --set RequestHalo=0)
  # Measured: 56.6 / 56.2 dB and 22 / 23 pixels off by more than 16 (at the top of the cut, where rays
  # graze the pieces' boxes); without the halo 47.5 dB but 270 pixels (a bright seam at z = 0); light 1:
  # 18.9 dB.
  function(lao_pvbatch_compare name image setups)
    add_test(NAME ParaView.Pvbatch.${name} COMMAND ${PVBATCH} ${scripts}/compare_images.py
      ${dir}/pvbatch-1rank.png ${dir}/${image} ${ARGN})
    set(fixtures pvbatch-1Rank)
    foreach(s ${setups})
      list(APPEND fixtures pvbatch-${s})
    endforeach()
    set_tests_properties(ParaView.Pvbatch.${name} PROPERTIES LABELS paraview ENVIRONMENT "${pvbatch_env}"
      TIMEOUT 120 FIXTURES_REQUIRED "${fixtures}")
  endfunction()
  lao_pvbatch_compare(2RanksMatch1Rank pvbatch-2ranks.png 2Ranks --min-psnr 40 --max-pixels 60)
  lao_pvbatch_compare(4RanksMatch1Rank pvbatch-4ranks.png 4Ranks --min-psnr 40 --max-pixels 60)
  lao_pvbatch_compare(2RanksWithoutHaloShowSeams pvbatch-2ranks-nohalo.png 2RanksWithoutHalo --min-pixels 120)
  lao_pvbatch_compare(LightChangesTheImage pvbatch-1rank-light1.png 1RankWithoutLAO --max-psnr 30)
  add_test(NAME ParaView.Pvbatch.RefusesAMissingInput COMMAND ${PVBATCH} ${scripts}/lao_render.py
    ${dir}/no-such-ct.nrrd ${dir}/never-written.png)
  set_tests_properties(ParaView.Pvbatch.RefusesAMissingInput PROPERTIES LABELS paraview
    ENVIRONMENT "${pvbatch_env}" PASS_REGULAR_EXPRESSION "^lao_render.py: [^\n]*no-such-ct.nrrd: no such file\n$")
else()
  foreach(t ${pvbatch_tests})
    add_test(NAME ParaView.Pvbatch.${t} COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${pvbatch_why}")
    set_tests_properties(ParaView.Pvbatch.${t} PROPERTIES LABELS paraview SKIP_REGULAR_EXPRESSION "skipped:")
  endforeach()
endif()
