    // LAO per sample (in place of VTK's shading implementation tag; composite blend, premultiplied sums in
    // g_fragColor as VTK's own code). The same sample as the own renderers (Logic/Core/RendererCore.h,
    // shadeSample): colour and opacity from the main TF, the LAO incident light as the ambient term (Eq. 2)
    // times the exposure, optionally the normalised diffuse and the specular term of a headlight, plus the
    // emission c_E (Eq. 8).
    if (!g_skip)
    {
      vec3 laoPos = g_dataPos + (u_laoJitter * laoJitter()) * g_dirStep;
      vec4 laoRaw = texture3D(in_volume[0], laoPos);
      float laoHUHere = laoHU(laoRaw);
      float laoS = laoTableCoordinate(laoHUHere);
      // Both tables over component 0's coordinate: the colour table is built over its range, the opacity
      // table (component 3's in the RGB layout) is remapped to it by LAOPresentation.
      float laoAlpha = texture2D(in_opacityTransferFunc_0[0], vec2(laoS, 0.0)).r;
      if (laoAlpha > 0.0)
      {
        vec3 laoAlbedo = texture2D(in_colorTransferFunc_0[0], vec2(laoS, 0.0)).rgb;
        vec3 laoRGB = laoAlbedo;
        if (u_laoUseLight > 0.0)
        {
          vec3 laoRead = vec3(u_laoFlatLight); // > 0: the light of a new state has not arrived yet
          if (u_laoFlatLight <= 0.0)
          {
            laoRead = laoLightOf(laoRaw);
            if (u_laoQuadratic > 0.0) // the mean of eight reads at +-1/2 cell (RendererCore.h, lightAt)
            {
              laoRead = vec3(0.0);
              for (int laoC = 0; laoC < 8; ++laoC)
              {
                vec3 laoO = vec3((laoC & 1) != 0 ? 0.5 : -0.5, (laoC & 2) != 0 ? 0.5 : -0.5,
                                 (laoC & 4) != 0 ? 0.5 : -0.5) * in_cellStep[0];
                laoRead += laoLightOf(texture3D(in_volume[0], laoPos + laoO));
              }
              laoRead *= 0.125;
            }
          }
          laoRGB *= u_laoExposure * laoRead;
        }
        if (u_laoPhong > 0.0)
        {
          // Central differences over +-1 voxel in index units, and the ray direction in index units; with
          // the spacing s the physical gradient is g / s and the physical ray d * s (the axes' rotation
          // changes no dot product), a two-sided headlight as the own renderers.
          vec3 laoG = vec3(laoHU(texture3D(in_volume[0], laoPos + vec3(in_cellStep[0].x, 0.0, 0.0))) -
                               laoHU(texture3D(in_volume[0], laoPos - vec3(in_cellStep[0].x, 0.0, 0.0))),
                           laoHU(texture3D(in_volume[0], laoPos + vec3(0.0, in_cellStep[0].y, 0.0))) -
                               laoHU(texture3D(in_volume[0], laoPos - vec3(0.0, in_cellStep[0].y, 0.0))),
                           laoHU(texture3D(in_volume[0], laoPos + vec3(0.0, 0.0, in_cellStep[0].z))) -
                               laoHU(texture3D(in_volume[0], laoPos - vec3(0.0, 0.0, in_cellStep[0].z)))) *
                      0.5;
          vec3 laoD = g_dirStep / in_cellStep[0];
          float laoLen = length(laoG / u_laoSpacing); // HU per mm
          float laoNdl = laoLen > 1e-6 ? abs(dot(laoG, laoD)) / (laoLen * length(laoD * u_laoSpacing)) : 1.0;
          float laoSpec = laoLen > 1e-6 ? u_laoKs * pow(laoNdl, u_laoSpecularPower) : 0.0;
          float laoDiffuse = u_laoKa + u_laoKd * laoNdl;
          laoRGB = laoRGB * (u_laoUseLight > 0.0 ? laoDiffuse * u_laoNorm : laoDiffuse) + vec3(laoSpec);
        }
        if (u_laoEmission > 0.0) laoRGB += laoEmissionAt(laoHUHere);
        g_srcColor = vec4(laoRGB * laoAlpha, laoAlpha);
        g_fragColor += (1.0 - g_fragColor.a) * g_srcColor;
      }
    }
