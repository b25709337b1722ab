<ServerManagerConfiguration>
  <!-- "LAO Volume" in the representation list of images: ParaView's image volume representation (all its
       properties: colour map, opacity function, unit distance) drawing the LAO shading with LAOLight. -->
  <ProxyGroup name="representations">
    <RepresentationProxy name="LAOVolumeRepresentation" class="vtkLAOVolumeRepresentation"
                         processes="client|renderserver|dataserver" si_class="vtkSIProxy"
                         base_proxygroup="representations" base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>The CT drawn with local ambient occlusion: the light is the point array LAOLight of the
      LAO Light filter's output, the main transfer function the colour map and opacity function.</Documentation>
      <IntVectorProperty name="LAOLighting" label="LAO Lighting" command="SetLAOLighting"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Off: every sample's light is 1 (no occlusion), for comparison.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LAOExposure" label="LAO Exposure" command="SetLAOExposure"
                            number_of_elements="1" default_values="2.0">
        <DoubleRangeDomain name="range" min="0.0" max="8.0" />
        <Documentation>Scales the light: 2 shows an open flat surface in its colour map colour.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LAOTransferFunction" label="LAO Transfer Function"
                         command="SetLAOTransferFunction" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="LAO Light's" />
          <Entry value="1" text="Color Map" />
        </EnumerationDomain>
        <Documentation>The main transfer function drawn: the one LAO Light made the light with (its preset
        or functions, and their shading coefficients), or this representation's colour map and opacity
        function.</Documentation>
      </IntVectorProperty>
    </RepresentationProxy>
    <Extension name="UniformGridRepresentation">
      <RepresentationType subproxy="LAOVolumeRepresentation" text="LAO Volume" />
      <SubProxy>
        <Proxy name="LAOVolumeRepresentation" proxygroup="representations"
               proxyname="LAOVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="LAO Volume">
            <Property name="LAOLighting" />
            <Property name="LAOExposure" />
            <Property name="LAOTransferFunction" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Representation"
                                       value="LAO Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
