//VTK::Shading::Dec
// LAO in VTK's GPU ray caster (Logic/LAOVTK/LAOPresentation.h): helpers of vtk_lao_shading_impl.glsl, after
// VTK's own declarations. C++ sets, each 0 or 1: LAO_RGB_LIGHT (components 1..3 are the light RGB, else
// component 1 is grey light), LAO_USE_LIGHT and LAO_PHONG (the shading mode), LAO_EMISSION,
// LAO_QUADRATIC, LAO_JITTER, LAO_FLAT_LIGHT (light u_laoFlatLight everywhere), and LAO_EMISSION_TABLE (the
// size of u_laoEmissionTable); the u_lao* uniforms are VTK custom uniforms, declared by VTK.

// VTK uploads the int16 components as SNORM16 textures (a texel reads value / 32767) in both VTK 9.1 and
// 9.2+; in_volume_scale/bias are not used: VTK sets them to 1 and 0 for dependent components.
float laoHU(vec4 t)
{
  return t.x * 32767.0;
}

// The TF tables' coordinate: VTK builds them over component 0's data range, u_laoHURange.
float laoTableCoordinate(float hu)
{
  return (hu - u_laoHURange.x) / (u_laoHURange.y - u_laoHURange.x);
}

// Stored light s means s * unit / 32767 (Logic/LAOCore/DisplayVolume.h).
vec3 laoLightOf(vec4 t)
{
#if LAO_RGB_LIGHT
  return u_laoLightUnit * t.yzw;
#else
  return vec3(u_laoLightUnit * t.y);
#endif
}

// c_E (Eq. 8) at a HU: the table samples it at LAO_EMISSION_TABLE points over [u_laoEmissionLo, Hi],
// constant beyond (the emission functions clamp at their end nodes).
vec3 laoEmissionAt(float hu)
{
  float x = clamp((hu - u_laoEmissionLo) / max(u_laoEmissionHi - u_laoEmissionLo, 1e-6), 0.0, 1.0) *
            float(LAO_EMISSION_TABLE - 1);
  int i = min(int(x), LAO_EMISSION_TABLE - 2);
  return mix(u_laoEmissionTable[i], u_laoEmissionTable[i + 1], x - float(i));
}

// The fraction of a step this pixel's samples are shifted by: the integer hash of the own renderers
// (Logic/LAOCore/Renderer.h, renderJitter; raycast.comp), so neighbouring pixels sample different planes.
float laoJitter()
{
  uint h = uint(gl_FragCoord.x) * 0x9E3779B1u ^ uint(gl_FragCoord.y) * 0x85EBCA77u;
  h ^= h >> 15u;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12u;
  h *= 0x297A2D39u;
  h ^= h >> 15u;
  return float(h >> 8u) * (1.0 / 16777216.0);
}
