// The GL LAO pass against the CPU reference on real OpenGL (headless EGL: llvmpipe here, a GPU elsewhere).
#include "LAOCore/Error.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/PackedLAO.h"
#include "LAOCore/Renderer.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLLAOPass.h"
#include "LAOGL/GLPackedLAOPass.h"
#include "LAOGL/GLProgram.h"
#include "LAOGL/GLRenderPass.h"
#include "LAOIO/VolumeIO.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>

namespace fs = std::filesystem;
using namespace lao;
using lao::multires::kEmptyLevel;

namespace {
gl::HeadlessContext& context() {
  static std::unique_ptr<gl::HeadlessContext> c = gl::HeadlessContext::create();
  c->makeCurrent();
  return *c;
}

// Why no OpenGL 4.3 context can be made here ("" when one can): then every GL test skips, saying why.
std::string glMissing() {
  static const std::string why = [] {
    try {
      context();
      return std::string();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  }();
  return why;
}
#define REQUIRE_GL()                                                                                         \
  if (const std::string why = glMissing(); !why.empty()) GTEST_SKIP() << "no OpenGL here: " << why

Volume blobs(int n) {
  return test::makeVolume(test::cube(n), [n](const glm::dvec3& p) {
    const double s = n / 32.0;
    const double a = glm::length(p - s * glm::dvec3(12, 14, 16)),
                 b = glm::length(p - s * glm::dvec3(21, 18, 13));
    return 1000.0 * std::clamp(std::max(6.0 * s - a, 4.0 * s - b), -1.0, 1.0);
  });
}

LAOParameters params() {
  LAOParameters p;
  p.radius = 6.0;
  p.offset = 0.5;
  p.opacityUnitDistance = 1.0;
  return p;
}

float channelDifference(const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 d = glm::abs(a - b);
  return std::max({d.x, d.y, d.z});
}

double maxDifference(const LightVolume& a, const LightVolume& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.voxels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, static_cast<double>(std::abs(a.voxels[i][c] - b.voxels[i][c])));
  return worst;
}

LightVolume cpu(const Volume& v, const VolumeProperty& vp, const LAOParameters& p, int directions = -1) {
  LAOReference ref(v, vp, p);
  LAOComputeOptions o;
  o.skipEmpty = false; // the GL pass computes every voxel
  if (directions < 0)
    ref.computeAll(o);
  else
    ref.addDirections(directions, o);
  return ref.result();
}
} // namespace

TEST(GLContext, HeadlessCoreContextWithComputeShaders) {
  REQUIRE_GL();
  const gl::GLInfo& i = context().info();
  std::printf("%s: %s, OpenGL %s\n", i.platform.c_str(), i.renderer.c_str(), i.version.c_str());
  EXPECT_GE(i.major * 10 + i.minor, 43);
  EXPECT_GE(i.max3DTextureSize, 256);
  EXPECT_NO_THROW(gl::checkCapabilities(64, 64, 64));
  try {
    gl::checkCapabilities(i.max3DTextureSize + 1, 8, 8);
    FAIL() << "oversized volume accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the largest 3D texture"), std::string::npos) << e.what();
  }
}

// Bound 1e-3: float arithmetic on both sides (the CPU row kernel accumulates in float too) and a different
// summation order; both read the same int16 voxels and the same tables.
TEST(GLLAOPass, MatchesCPUReference) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(32);
  VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  LAOParameters p = params();
  p.emission.enabled = true;
  p.emission.color.points = {{300, {1, 0.4, 0.1}}};
  p.emission.strength.points = {{300, 0}, {900, 0.8}};
  p.absorption.enabled = true;
  p.absorption.opacity.points = {{-1000, 0.02}, {1000, 0.9}};
  p.weightBias = 0.4;
  gl::GLLAOPass pass(v, vp, p);
  pass.computeAll();
  const double d = maxDifference(pass.download(), cpu(v, vp, p));
  std::printf("synthetic 32^3, emission + absorption: max |GL - CPU| = %.2e\n", d);
  EXPECT_LE(d, 1e-3);
}

TEST(GLLAOPass, ClipPlanesMatchCPU) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(32);
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  LAOParameters p = params();
  p.clipPlanes = {{{16, 0, 0}, {1, 0, 0}}, {{0, 0, 20}, {0.2, 0, -1}}};
  for (ClipMode m : {ClipMode::Cropped, ClipMode::Context}) {
    p.clipMode = m;
    gl::GLLAOPass pass(v, vp, p);
    pass.computeAll();
    EXPECT_LE(maxDifference(pass.download(), cpu(v, vp, p)), 1e-3) << toString(m);
  }
}

// After k directions the GL result is the CPU's Eq. 9 mean of the same k directions.
TEST(GLLAOPass, ProgressiveMatchesCPUAfterEachStep) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(24);
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const LAOParameters p = params();
  gl::GLLAOPass pass(v, vp, p);
  for (int k : {1, 2, 5}) {
    pass.addDirections(k - pass.directionsDone());
    EXPECT_EQ(pass.directionsDone(), k);
    EXPECT_LE(maxDifference(pass.download(), cpu(v, vp, p, k)), 1e-3) << "after " << k << " directions";
  }
  pass.addDirections(pass.directionCount()); // more than are left: clamped to the rest
  EXPECT_EQ(pass.directionsDone(), pass.directionCount());
  EXPECT_LE(maxDifference(pass.download(), cpu(v, vp, p)), 1e-3);
}

TEST(GLLAOPass, HeadCTMatchesCPUReference) {
  REQUIRE_GL();
  const fs::path head = fs::path(LAO_SHARED_DATA) / "ct" / "slicer_ctheadaxial_64";
  if (!fs::is_directory(head))
    GTEST_SKIP() << "head CT not found at '" << head.string() << "' (set LAO_SHARED_DATA)";
  context();
  const Volume v = readVolume(head.string()).volume;
  VolumeProperty vp;
  vp.color.points = {{0, {1, 1, 1}}, {4000, {1, 1, 1}}};
  vp.scalarOpacity.points = {{0, 0}, {500, 0}, {1200, 0.6}, {4000, 0.8}};
  LAOParameters p;
  p.radius = 12.0;
  gl::GLLAOPass pass(v, vp, p);
  pass.computeAll();
  const double d = maxDifference(pass.download(), cpu(v, vp, p));
  std::printf("head CT 64x64x93: max |GL - CPU| = %.2e\n", d);
  EXPECT_LE(d, 1e-3);
}

// The packed GL pass on the real head CT under a budget that mixes levels, against the CPU exact method on
// the same layout. Bound as in MatchesCPUExactMethod: one half-float store (4.9e-4 for light below 1).
TEST(GLPackedLAOPass, HeadCTMatchesCPUExactMethod) {
  REQUIRE_GL();
  const fs::path head = fs::path(LAO_SHARED_DATA) / "ct" / "slicer_ctheadaxial_64";
  if (!fs::is_directory(head))
    GTEST_SKIP() << "head CT not found at '" << head.string() << "' (set LAO_SHARED_DATA)";
  context();
  const Volume v = readVolume(head.string()).volume;
  VolumeProperty vp;
  vp.color.points = {{0, {1, 1, 1}}, {4000, {1, 1, 1}}};
  vp.scalarOpacity.points = {{0, 0}, {500, 0}, {1200, 0.6}, {4000, 0.8}};
  LAOParameters p;
  p.radius = 8.0;
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = selectLOD(py, vp, p, {}).bytes / 3;
  const LODSelection sel = selectLOD(py, vp, p, st);
  ASSERT_GT(sel.histogram[1] + sel.histogram[2], 0) << "the budget should mix levels";
  const PackedVolume pv(py, sel.level);
  PackedLAO cpuPass(pv, vp, p, PackedLAOMethod::Exact);
  ASSERT_TRUE(cpuPass.computeAll());
  gl::GLPackedLAOPass glPass(pv, vp, p);
  glPass.computeAll();
  std::vector<glm::vec3> atlas, blocks;
  glPass.download(&atlas, &blocks);
  double worst = 0.0;
  long occluded = 0;
  for (std::size_t i = 0; i < atlas.size(); ++i) {
    worst = std::max(worst, static_cast<double>(channelDifference(atlas[i], cpuPass.atlasLight()[i])));
    occluded += atlas[i].x < 0.8f;
  }
  std::printf("head CT 64x64x93, packed (%.1fx reduction): max |GL - CPU exact| = %.2e\n", sel.reduction,
              worst);
  EXPECT_LE(worst, 1e-3);
  EXPECT_GT(occluded, 1000) << "the comparison should include shadowed texels";
}

TEST(GLProgram, CompileErrorsNameFileAndLine) {
  REQUIRE_GL();
  context();
  try {
    gl::computeProgramFromText(
        "#version 430 core\nlayout(local_size_x = 1) in;\nvoid main() { undefinedCall(); }\n", "broken.comp");
    FAIL() << "broken shader compiled";
  } catch (const Error& e) {
    // One line: the file, the driver's first message with its line; the whole log for --verbose.
    const std::string m = e.what();
    EXPECT_NE(m.find("compiling shader broken.comp failed"), std::string::npos) << m;
    EXPECT_NE(m.find("broken.comp:3"), std::string::npos) << m; // the driver's line, with the file name
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(e.detail().find("broken.comp:3"), std::string::npos) << e.detail();
  }
  EXPECT_THROW(gl::computeProgram("no_such_shader.comp"), Error);
}

// Uniform names are checked: a misspelt one throws naming itself and the program, in every build type.
TEST(GLProgram, MisspeltUniformThrowsNamingIt) {
  REQUIRE_GL();
  context();
  const gl::GLProgram prog =
      gl::computeProgramFromText("#version 430 core\nlayout(local_size_x = 1) in;\n"
                                 "layout(std430, binding = 0) writeonly buffer Out { float v[]; };\n"
                                 "uniform float gain;\nvoid main() { v[0] = gain; }\n",
                                 "uniforms.comp");
  EXPECT_NO_THROW(prog.set("gain", 2.0f));
  try {
    prog.set("gian", 2.0f);
    FAIL() << "misspelt uniform accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'gian'"), std::string::npos) << m;
    EXPECT_NE(m.find("uniforms.comp"), std::string::npos) << m;
  }
  EXPECT_THROW(gl::computeProgram("lao_full.comp").set("sampels", 3), Error); // the passes' programs too
}

// The GPU's clip-plane functions (clip_planes.glsl, included by both LAO shaders) against the C++ ones they
// copy (Classification.h), on the planes LAOSetup gives every pass: projections onto the kept region within
// float rounding (1e-4 index units), and the same removed / near-kept decisions wherever a point is not
// within 1e-4 of a decision boundary.
TEST(GLClipPlanes, MatchCPUProjectionOntoKeptRegion) {
  REQUIRE_GL();
  context();
  Geometry g = test::cube(32);
  g.spacing = {0.8, 1.1, 2.0};
  LAOParameters p = params();
  p.clipPlanes = {{{10, 0, 0}, {1, 0.3, 0}}, {{0, 0, 40}, {0.2, -0.1, -1}}, {{0, 20, 0}, {0, 1, 0.5}}};
  const LAOSetup setup(g, {0, 1}, test::constantOpacity(0.1), p);
  const std::vector<glm::vec4>& planes = setup.clipIndex;
  ASSERT_EQ(planes.size(), 3u);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-4.0f, 36.0f);
  std::vector<glm::vec4> points(4096);
  for (glm::vec4& q : points) q = glm::vec4(u(rng), u(rng), u(rng), 0.0f);
  const gl::GLProgram prog = gl::computeProgramFromText(
      "#version 430 core\n#include \"MultiresConstants.h\"\n#include \"clip_planes.glsl\"\n"
      "layout(local_size_x = 64) in;\n"
      "layout(std430, binding = 0) readonly buffer In { vec4 points[]; };\n"
      "layout(std430, binding = 1) writeonly buffer Out { vec4 result[]; };\n"
      "void main() {\n  uint i = gl_GlobalInvocationID.x;\n  vec3 p = points[i].xyz;\n"
      "  result[i] = vec4(projectToKept(p), float(clipped(p)) + 2.0 * float(nearKept(p, 1.0)));\n}\n",
      "clip_test.comp");
  const gl::Buffer in = gl::uploadBuffer(points.data(), points.size() * sizeof(glm::vec4));
  gl::Buffer out = gl::newBuffer();
  glNamedBufferStorage(out.id(), static_cast<GLsizeiptr>(points.size() * sizeof(glm::vec4)), nullptr, 0);
  prog.set("clipCount", static_cast<int>(planes.size()));
  prog.set("clip", planes);
  prog.use();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, in.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, out.id());
  glDispatchCompute(static_cast<GLuint>(points.size() / 64), 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT); // the read-back below sees the shader's stores
  std::vector<glm::vec4> gpu(points.size());
  glGetNamedBufferSubData(out.id(), 0, static_cast<GLsizeiptr>(gpu.size() * sizeof(glm::vec4)), gpu.data());
  ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  double worst = 0.0;
  int removed = 0, moved = 0, compared = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::vec3 q(points[i]);
    const glm::vec3 cpu = projectToKept(planes, q);
    worst = std::max(worst, static_cast<double>(glm::length(glm::vec3(gpu[i]) - cpu)));
    float margin = 1e30f; // distance of the two decisions from their boundaries
    for (const glm::vec4& c : planes) {
      const glm::vec3 n(c);
      const float at = glm::dot(n, q) + c.w;
      margin = std::min({margin, std::abs(at), std::abs(at + std::abs(n.x) + std::abs(n.y) + std::abs(n.z))});
    }
    const bool cut = removedByClip(planes, q);
    removed += cut;
    moved += cpu != q;
    if (margin < 1e-4f) continue;
    ++compared;
    EXPECT_EQ(gpu[i].w, static_cast<float>(cut) + 2.0f * static_cast<float>(nearKept(planes, q, 1.0f)))
        << "point " << i;
  }
  std::printf("clip planes: %d of %zu points removed, max |GPU - CPU| projection = %.2e\n", removed,
              points.size(), worst);
  EXPECT_LE(worst, 1e-4);
  EXPECT_GT(removed, 1000);
  EXPECT_EQ(moved, removed) << "projection moves exactly the removed points";
  EXPECT_GT(compared, 4000);
}

// The GL ray caster against the CPU renderer: same camera model and shading, PSNR >= 45 dB (float vs double
// ray setup moves a few edge samples by one grid step; everything else is the same arithmetic).
TEST(GLRenderPass, MatchesCPURenderer) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(32);
  VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  vp.color.points = {{-1000, {0.2, 0.3, 0.9}}, {0, {0.9, 0.6, 0.4}}, {1000, {1, 1, 0.9}}};
  LAOParameters p = params();
  p.emission.enabled = true;
  p.emission.color.points = {{300, {1, 0.4, 0.1}}};
  p.emission.strength.points = {{300, 0}, {900, 0.3}};
  p.clipPlanes = {{{0, 0, 18}, {0.1, 0.2, -1}}};
  gl::GLLAOPass glLight(v, vp, p);
  glLight.computeAll();
  LAOReference cpuLight(v, vp, p);
  LAOComputeOptions o;
  o.skipEmpty = false;
  cpuLight.computeAll(o);
  const gl::GLRenderPass glr(v, vp, p);
  RenderSettings rs;
  rs.width = 96;
  rs.height = 80;
  for (Projection proj : {Projection::Orthographic, Projection::Perspective})
    for (Shading sh : {Shading::None, Shading::LAO, Shading::Phong, Shading::LAOPhong}) {
      rs.shading = sh;
      const Camera cam = Camera::fromView(ViewPreset::Left, v.geometry, proj);
      const RGBImage a = renderVolume(v, vp, p, &cpuLight.result(), cam, rs);
      const RGBImage b = glr.render(cam, rs, &glLight);
      const double db = psnr(a, b);
      EXPECT_GT(meanLuminance(b, 0, 0, rs.width, rs.height), 3.0) << "empty image"; // the blobs cover ~10%
      std::printf("%s %s: PSNR %.1f dB\n", proj == Projection::Orthographic ? "ortho" : "persp", toString(sh),
                  db);
      EXPECT_GE(db, 45.0) << toString(sh);
    }
}

// A slab cut in half: in cropped mode the removed half casts no ambient shadow on the cut face, so the face
// is brighter than in context mode, where the removed tissue still occludes it.
TEST(GLRenderPass, CutFaceBrighterInCroppedMode) {
  REQUIRE_GL();
  context();
  const Volume v = test::makeVolume(test::cube(32), [](const glm::dvec3& p) {
    return p.y > 8 && p.y < 24 && p.z > 4 && p.z < 28 ? 1000.0 : -1000.0;
  });
  const VolumeProperty vp = test::stepOpacity(0.0, 500.0);
  LAOParameters p = params();
  p.clipPlanes = {{{16, 0, 0}, {-1, 0, 0}}}; // keep x <= 16: the cut face looks towards +x (patient left)
  RenderSettings rs;
  rs.width = rs.height = 64;
  const Camera cam = Camera::fromView(ViewPreset::Left, v.geometry, Projection::Orthographic);
  double lum[2];
  for (int m = 0; m < 2; ++m) {
    p.clipMode = m == 0 ? ClipMode::Cropped : ClipMode::Context;
    gl::GLLAOPass light(v, vp, p);
    light.computeAll();
    lum[m] = meanLuminance(gl::GLRenderPass(v, vp, p).render(cam, rs, &light), 24, 24, 40, 40);
  }
  std::printf("cut face luminance: cropped %.1f, context %.1f\n", lum[0], lum[1]);
  EXPECT_GT(lum[0], 1.3 * lum[1]);
}

// The packed GL pass against PackedLAO's exact method (same blend, adaptive steps and tables): every used
// atlas texel and every unstored block's light within 1e-3, at a budget that mixes 16^3, 8^3 and 4^3 blocks.
TEST(GLPackedLAOPass, MatchesCPUExactMethod) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(40);
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  LAOParameters p = params();
  p.emission.enabled = true;
  p.emission.color.points = {{300, {1, 0.4, 0.1}}};
  p.emission.strength.points = {{300, 0}, {900, 0.8}};
  p.clipPlanes = {{{0, 0, 21}, {0.1, 0.1, -1}}}; // removed texels take the cut's light on both sides
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = 250000;
  st.emptyLevel = kEmptyLevel; // unstored empty blocks too
  const LODSelection sel = selectLOD(py, vp, p, st);
  ASSERT_GT(sel.histogram[1] + sel.histogram[2], 0) << "the budget should mix levels";
  const PackedVolume pv(py, sel.level);
  PackedLAO cpuPass(pv, vp, p, PackedLAOMethod::Exact);
  ASSERT_TRUE(cpuPass.computeAll());
  gl::GLPackedLAOPass glPass(pv, vp, p);
  glPass.computeAll();
  std::vector<glm::vec3> atlas, blocks;
  glPass.download(&atlas, &blocks);
  double worst = 0.0;
  for (std::size_t i = 0; i < atlas.size(); ++i)
    worst = std::max(worst, static_cast<double>(channelDifference(atlas[i], cpuPass.atlasLight()[i])));
  for (int b = 0; b < py.blockCount(); ++b)
    if (pv.level(b) == kEmptyLevel)
      worst = std::max(worst, static_cast<double>(channelDifference(blocks[b], cpuPass.blockLight()[b])));
  std::printf("packed 40^3, mixed levels: max |GL - CPU exact| = %.2e\n", worst);
  // Bound: each store into the RGBA16F atlas is off by at most one half-float ulp (GL lets the conversion
  // truncate; llvmpipe does): 2^-11 relative, 9.8e-4 for light below 2. 18 directions are one store; float
  // arithmetic on both sides adds about 1e-6.
  EXPECT_LE(worst, 1e-3);
  long occluded = 0; // the comparison is not between untouched images: many texels are really shadowed
  for (const glm::vec3& a : atlas) occluded += a.x < 0.8f;
  EXPECT_GT(occluded, 1000);
}

// The packed GL ray caster against the CPU's exact packed renderer (per-sample blend, same adaptive steps
// and empty-block skipping), with the light of the matching LAO passes; PSNR >= 45 dB.
TEST(GLRenderPass, PackedMatchesCPUExactPackedRenderer) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(40);
  VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  vp.color.points = {{-1000, {0.2, 0.3, 0.9}}, {0, {0.9, 0.6, 0.4}}, {1000, {1, 1, 0.9}}};
  const LAOParameters p = params();
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = 250000;
  const PackedVolume pv(py, selectLOD(py, vp, p, st).level);
  PackedLAO cpuLight(pv, vp, p, PackedLAOMethod::Exact);
  ASSERT_TRUE(cpuLight.computeAll());
  gl::GLPackedLAOPass glLight(pv, vp, p);
  glLight.computeAll();
  const gl::GLRenderPass glr(pv, vp, p);
  RenderSettings rs;
  rs.width = rs.height = 64;
  for (Shading sh : {Shading::None, Shading::LAO, Shading::LAOPhong}) {
    rs.shading = sh;
    const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective);
    const RGBImage a = renderPacked(pv, vp, p, &cpuLight, cam, rs, nullptr, true);
    const RGBImage b = glr.render(cam, rs, &glLight);
    const double db = psnr(a, b);
    std::printf("packed %s: PSNR %.1f dB\n", toString(sh), db);
    EXPECT_GT(meanLuminance(b, 0, 0, rs.width, rs.height), 3.0) << "empty image";
    EXPECT_GE(db, 45.0) << toString(sh);
  }
}

// An atlas deeper than the largest 3D texture (lowered with LAO_GL_MAX_3D_TEXTURE) is split along z into
// several textures. The split pass lights every texel as one texture holding the same atlas does, the
// light on the CT grid is the near-cubic atlas's, and the split render pass draws the same image (within
// the GL bound: the two layouts are different shader programs).
TEST(GLPackedLAOPass, AnAtlasSplitIntoSeveralTexturesLightsAndRendersAsOne) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(40);
  VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  vp.color.points = {{-1000, {0.2, 0.3, 0.9}}, {0, {0.9, 0.6, 0.4}}, {1000, {1, 1, 0.9}}};
  LAOParameters p = params();
  p.emission.enabled = true;
  p.emission.color.points = {{300, {1, 0.4, 0.1}}};
  p.emission.strength.points = {{300, 0}, {900, 0.8}};
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = 250000;
  const LODSelection sel = selectLOD(py, vp, p, st);
  const PackedVolume cube(py, sel.level), tall(py, sel.level, 16); // tall: one slot wide and high
  ASSERT_EQ(tall.atlasSize().x, 16);
  ASSERT_EQ(tall.atlasSize().y, 16);
  const int slots = tall.atlasSize().z / 16;
  ASSERT_GE(slots, 3) << "too few slots to split";
  const gl::GLPackedTextures cubeTex(cube), tallOne(tall);
  ASSERT_EQ(tallOne.atlasParts(), 1);
  const int depth = 16 * ((slots + 2) / 3); // three parts, the last one shorter where slots % 3 != 0
  ASSERT_EQ(setenv("LAO_GL_MAX_3D_TEXTURE", std::to_string(depth).c_str(), 1), 0);
  const gl::GLPackedTextures tallSplit(tall);
  unsetenv("LAO_GL_MAX_3D_TEXTURE");
  ASSERT_EQ(tallSplit.atlasParts(), (slots + depth / 16 - 1) / (depth / 16));
  ASSERT_GE(tallSplit.atlasParts(), 2);
  EXPECT_EQ(tallSplit.partDepth(), depth);

  gl::GLPackedLAOPass one(tallOne, vp, p), split(tallSplit, vp, p), cubic(cubeTex, vp, p);
  for (gl::GLPackedLAOPass* pass : {&one, &split, &cubic}) pass->computeAll();
  std::vector<glm::vec3> a1, b1, a2, b2, a3, b3;
  one.download(&a1, &b1);
  split.download(&a2, &b2);
  cubic.download(&a3, &b3);
  ASSERT_EQ(a2.size(), tall.atlas().size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a1.size(); ++i)
    worst = std::max(worst, static_cast<double>(channelDifference(a1[i], a2[i])));
  for (std::size_t b = 0; b < b1.size(); ++b)
    worst = std::max(worst, static_cast<double>(channelDifference(b1[b], b2[b])));
  const LightVolume onGrid = tall.reconstructField(a2, b2), cubeGrid = cube.reconstructField(a3, b3);
  double worstGrid = 0.0;
  long occluded = 0;
  for (std::size_t i = 0; i < onGrid.voxels.size(); ++i) {
    worstGrid =
        std::max(worstGrid, static_cast<double>(channelDifference(onGrid.voxels[i], cubeGrid.voxels[i])));
    occluded += onGrid.voxels[i].x < 0.8f;
  }
  std::printf(
      "atlas %dx%dx%d in %d textures of depth %d: |split - one| %.2e, on the grid |split - cube| %.2e\n",
      tall.atlasSize().x, tall.atlasSize().y, tall.atlasSize().z, tallSplit.atlasParts(), depth, worst,
      worstGrid);
  EXPECT_LE(worst, 1e-3); // one half-float ulp of each store, as MatchesCPUExactMethod
  EXPECT_LE(worstGrid, 1e-3);
  EXPECT_GT(occluded, 1000) << "the light compared is really shadowed";

  const gl::GLRenderPass splitRender(tallSplit, vp, p), cubeRender(cubeTex, vp, p);
  RenderSettings rs;
  rs.width = rs.height = 64;
  rs.shading = Shading::LAOPhong;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective);
  const RGBImage x = splitRender.render(cam, rs, &split), y = cubeRender.render(cam, rs, &cubic);
  const double db = psnr(x, y);
  std::printf("split vs cubic atlas render: PSNR %.1f dB\n", db);
  EXPECT_GT(meanLuminance(x, 0, 0, rs.width, rs.height), 3.0) << "empty image";
  EXPECT_GE(db, 45.0);
}

// Invalidation levels: a camera change uploads nothing; an LAO-parameter change only the new LAO pass's
// tables; a TF change the new tables plus the new LOD's atlas and indices, into the shared textures, after
// which both passes match the CPU on the new layout.
TEST(GLVolumeTextures, EachChangeUploadsOnlyWhatItInvalidates) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(40);
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const LAOParameters p = params();
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = 250000;
  const PackedVolume pv(py, selectLOD(py, vp, p, st).level);
  gl::GLPackedTextures tex(pv);
  gl::GLPackedLAOPass lao(tex, vp, p);
  lao.computeAll();
  const gl::GLRenderPass render(tex, vp, p);
  RenderSettings rs;
  rs.width = rs.height = 48;
  rs.shading = Shading::LAO;
  render.render(Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective), rs, &lao);

  std::size_t before = gl::uploadedBytes();
  render.render(Camera::fromView(ViewPreset::Left, v.geometry, Projection::Orthographic), rs, &lao);
  EXPECT_EQ(gl::uploadedBytes() - before, 0u) << "a camera change uploaded data";

  const std::size_t tableEntries = static_cast<std::size_t>(tex.range().hi - tex.range().lo) + 2;
  LAOParameters p2 = p;
  p2.radius = 4.0;
  before = gl::uploadedBytes();
  gl::GLPackedLAOPass lao2(tex, vp, p2);
  EXPECT_EQ(gl::uploadedBytes() - before,
            tableEntries * (sizeof(float) + 4 * sizeof(float)) + lao2.directionCount() * 4 * sizeof(float))
      << "an LAO-parameter change uploads its depth and emission tables and its directions only";
  lao2.computeAll();
  before = gl::uploadedBytes();
  render.render(Camera::fromView(ViewPreset::Left, v.geometry, Projection::Orthographic), rs, &lao2);
  EXPECT_EQ(gl::uploadedBytes() - before, 0u);

  const VolumeProperty vp2 = test::stepOpacity(950.0, 40.0); // a TF change: only the cores, a new LOD
  const PackedVolume pv2(py, selectLOD(py, vp2, p, st).level);
  ASSERT_NE(pv2.forwardIndex(), pv.forwardIndex()) << "the TF change should change the LOD";
  before = gl::uploadedBytes();
  tex.update(pv2);
  EXPECT_EQ(gl::uploadedBytes() - before, pv2.atlas().size() * 2 + pv2.forwardIndex().size() * 8 +
                                              pv2.reverseIndex().size() * 8 + pv2.blockValues().size() * 2);
  gl::GLPackedLAOPass lao3(tex, vp2, p);
  lao3.computeAll();
  const gl::GLRenderPass render3(tex, vp2, p);
  PackedLAO cpu(pv2, vp2, p, PackedLAOMethod::Exact);
  ASSERT_TRUE(cpu.computeAll());
  std::vector<glm::vec3> atlas, blocks;
  lao3.download(&atlas, &blocks);
  double worst = 0.0;
  for (std::size_t i = 0; i < atlas.size(); ++i)
    worst = std::max(worst, static_cast<double>(channelDifference(atlas[i], cpu.atlasLight()[i])));
  EXPECT_LE(worst, 1e-3);
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective);
  const RGBImage a = renderPacked(pv2, vp2, p, &cpu, cam, rs, nullptr, true),
                 b = render3.render(cam, rs, &lao3);
  EXPECT_GT(meanLuminance(b, 0, 0, rs.width, rs.height), 3.0) << "empty image";
  EXPECT_GE(psnr(a, b), 45.0);
}

// Progressive on the packed layout: after k directions the GL atlas is the CPU's Eq. 9 mean of the same k
// directions (each addDirections call is one half-float store of at most 4.9e-4 here, where the light stays
// below 1; Eq. 9 scales the earlier stores' errors by k0 / k); asking for more than are left runs the rest.
TEST(GLPackedLAOPass, ProgressiveMatchesCPUAfterEachStep) {
  REQUIRE_GL();
  context();
  const Volume v = blobs(24);
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const LAOParameters p = params();
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = 60000;
  const PackedVolume pv(py, selectLOD(py, vp, p, st).level);
  gl::GLPackedLAOPass gpu(pv, vp, p);
  PackedLAO cpu(pv, vp, p, PackedLAOMethod::Exact);
  for (int k : {1, 3, gpu.directionCount()}) {
    gpu.addDirections(k - gpu.directionsDone());
    ASSERT_TRUE(cpu.addDirections(k - cpu.directionsDone()));
    ASSERT_EQ(gpu.directionsDone(), k);
    std::vector<glm::vec3> atlas, blocks;
    gpu.download(&atlas, &blocks);
    double worst = 0.0;
    for (std::size_t i = 0; i < atlas.size(); ++i)
      worst = std::max(worst, static_cast<double>(channelDifference(atlas[i], cpu.atlasLight()[i])));
    EXPECT_LE(worst, 1e-3) << "after " << k << " directions";
  }
  gl::GLPackedLAOPass fresh(pv, vp, p);
  fresh.addDirections(fresh.directionCount() + 5);
  EXPECT_EQ(fresh.directionsDone(), fresh.directionCount());
  std::vector<glm::vec3> atlas, blocks;
  fresh.download(&atlas, &blocks);
  double worst = 0.0;
  for (std::size_t i = 0; i < atlas.size(); ++i)
    worst = std::max(worst, static_cast<double>(channelDifference(atlas[i], cpu.atlasLight()[i])));
  EXPECT_LE(worst, 1e-3) << "all directions in one call";
}
