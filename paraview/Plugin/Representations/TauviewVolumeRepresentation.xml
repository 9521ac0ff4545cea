<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="TauviewVolumeRepresentation"
      class="vtkTauviewVolumeRepresentation"
      processes="client|renderserver|dataserver"
      base_proxygroup="representations"
      base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>
        ParaView's volume representation of image data with tauview's pre-integrated SIMD CPU
        raycaster as its mapper (colour and opacity from the volume's transfer functions).
      </Documentation>
      <IntVectorProperty name="TauviewMethod" command="SetTauviewMethod"
        number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="standard" />
          <Entry value="1" text="preint" />
          <Entry value="2" text="preint-simple" />
          <Entry value="3" text="preint-exact" />
          <Entry value="4" text="preint-full" />
          <Entry value="5" text="reference" />
        </EnumerationDomain>
        <Documentation>Classification: point sampling or one of the pre-integrated methods.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TauviewSampleDistance" command="SetTauviewSampleDistance"
        number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0.01" max="8" />
        <Documentation>Sample distance d in world units.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TauviewThreshold" command="SetTauviewThreshold"
        number_of_elements="1" default_values="0">
        <Documentation>Data value below which segments are skipped (0: off).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TauviewEarlyRayTermination" command="SetTauviewEarlyRayTermination"
        number_of_elements="1" default_values="0.004">
        <DoubleRangeDomain name="range" min="0" max="0.5" />
        <Documentation>Stop a ray when its translucency falls below this (0: off).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TauviewEmptySpaceSkipping" command="SetTauviewEmptySpaceSkipping"
        number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Skip macrocells the transfer function makes transparent.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TauviewThreads" command="SetTauviewThreads"
        number_of_elements="1" default_values="0">
        <Documentation>Render threads per rank (0: one per hardware thread).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TauviewLight" command="SetTauviewLight"
        number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="headlight" />
          <Entry value="1" text="fixed" />
        </EnumerationDomain>
        <Documentation>The light of shading (Shade, Ambient, Diffuse, Specular and SpecularPower
          are the volume property's): at the camera, or fixed in the scene.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TauviewLightAzimuth" command="SetTauviewLightAzimuth"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-360" max="360" />
        <Documentation>Fixed light: azimuth in degrees (0: from +z, 90: from +x).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TauviewLightElevation" command="SetTauviewLightElevation"
        number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-90" max="90" />
        <Documentation>Fixed light: elevation in degrees (90: from +y).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TauviewGradientOpacity" command="SetTauviewGradientOpacity"
        number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>With Shade on: scale each sample's opacity by its gradient magnitude,
          0 at the range's low end, 1 from its high end.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TauviewGradientOpacityRange" command="SetTauviewGradientOpacityRange"
        number_of_elements="2" default_values="0 1">
        <Documentation>Gradient magnitudes (data units per world unit) where the gradient
          opacity ramp starts and reaches 1.</Documentation>
      </DoubleVectorProperty>
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <RepresentationType subproxy="TauviewVolumeRepresentation" text="tauview Volume" />
      <SubProxy>
        <Proxy name="TauviewVolumeRepresentation"
          proxygroup="representations" proxyname="TauviewVolumeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <Property name="TauviewMethod" />
          <Property name="TauviewSampleDistance" />
          <Property name="TauviewThreshold" />
          <Property name="TauviewEarlyRayTermination" />
          <Property name="TauviewEmptySpaceSkipping" />
          <Property name="TauviewThreads" />
          <Property name="TauviewLight" />
          <Property name="TauviewLightAzimuth" />
          <Property name="TauviewLightElevation" />
          <Property name="TauviewGradientOpacity" />
          <Property name="TauviewGradientOpacityRange" />
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
