    // LAO per sample (in place of VTK's shading implementation tag; composite blend, premultiplied sums in
    // g_fragColor as VTK's own code). The same sample as the own renderers (Logic/LAOCore/RendererCore.h,
    // shadeSample): colour and opacity from the main TF, the LAO incident light as the ambient term (Eq. 2)
    // times the exposure, optionally the normalised diffuse and the specular term of a headlight, plus the
    // emission c_E (Eq. 8). The shading mode and the options are #defines, not uniforms: a software OpenGL
    // (llvmpipe) runs the body of an if on a uniform that is false (measured: the phong term's reads cost
    // 1.5x the frame while off).
    if (!g_skip)
    {
#if LAO_JITTER
      vec3 laoPos = g_dataPos + laoJitter() * g_dirStep;
#else
      vec3 laoPos = g_dataPos;
#endif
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
#if LAO_QUADRATIC || LAO_PHONG
        // The texels at the eight corners +-1/2 cell: the quadratic light read and the gradient share them.
        vec4 laoCorner[8];
        for (int laoC = 0; laoC < 8; ++laoC)
        {
          vec3 laoO = vec3((laoC & 1) != 0 ? 0.5 : -0.5, (laoC & 2) != 0 ? 0.5 : -0.5,
                           (laoC & 4) != 0 ? 0.5 : -0.5) * in_cellStep[0];
          laoCorner[laoC] = texture3D(in_volume[0], laoPos + laoO);
        }
#endif
#if LAO_USE_LIGHT
#if LAO_FLAT_LIGHT
        vec3 laoRead = vec3(u_laoFlatLight); // the light of a new state has not arrived yet
#elif LAO_QUADRATIC
        vec3 laoRead = vec3(0.0); // the mean of the eight corner reads (RendererCore.h, lightAt)
        for (int laoC = 0; laoC < 8; ++laoC) laoRead += laoLightOf(laoCorner[laoC]);
        laoRead *= 0.125;
#else
        vec3 laoRead = laoLightOf(laoRaw);
#endif
        laoRGB *= u_laoExposure * laoRead;
#endif
#if LAO_PHONG
        // The gradient from the HU at the eight corners, per axis the mean difference over one voxel, in
        // index units (RendererCore.h, shadeSample), and the ray direction in index units; with the spacing
        // s the physical gradient is g / s and the physical ray d * s (the axes' rotation changes no dot
        // product), a two-sided headlight as the own renderers.
        vec3 laoG = vec3(0.0);
        for (int laoC = 0; laoC < 8; ++laoC)
          laoG += 0.25 * vec3((laoC & 1) != 0 ? 1.0 : -1.0, (laoC & 2) != 0 ? 1.0 : -1.0,
                              (laoC & 4) != 0 ? 1.0 : -1.0) * laoHU(laoCorner[laoC]);
        vec3 laoD = g_dirStep / in_cellStep[0];
        float laoLen = length(laoG / u_laoSpacing); // HU per mm
        float laoNdl = laoLen > 1e-6 ? abs(dot(laoG, laoD)) / (laoLen * length(laoD * u_laoSpacing)) : 1.0;
        float laoSpec = laoLen > 1e-6 ? u_laoKs * pow(laoNdl, u_laoSpecularPower) : 0.0;
        float laoDiffuse = u_laoKa + u_laoKd * laoNdl;
#if LAO_USE_LIGHT
        laoRGB = laoRGB * (laoDiffuse * u_laoNorm) + vec3(laoSpec);
#else
        laoRGB = laoRGB * laoDiffuse + vec3(laoSpec);
#endif
#endif
#if LAO_EMISSION
        laoRGB += laoEmissionAt(laoHUHere);
#endif
        g_srcColor = vec4(laoRGB * laoAlpha, laoAlpha);
        g_fragColor += (1.0 - g_fragColor.a) * g_srcColor;
      }
    }
