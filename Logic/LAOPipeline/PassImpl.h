#pragma once
// The four pass implementations behind LAOPass (CPUPasses.cxx, GLPasses.cxx); only PassFactory.cxx makes
// them.
#include "LAOPipeline/PassFactory.h"

namespace lao {

std::unique_ptr<LAOPass> makeCPUFullPass(const PassInputs& in);
std::unique_ptr<LAOPass> makeCPUPackedPass(const PassInputs& in, const PackedVolume& packed);
// Both throw lao::Error when the driver cannot build them (a shader that does not compile, ...).
std::unique_ptr<LAOPass> makeGLFullPass(const PassInputs& in, const gl::GLVolumeTexture& ct);
std::unique_ptr<LAOPass> makeGLPackedPass(const PassInputs& in, const gl::GLPackedTextures& textures);

} // namespace lao
