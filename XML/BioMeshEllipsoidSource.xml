<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="BioMeshEllipsoidSource" class="vtkBioMeshEllipsoidSource" label="BioMesh Ellipsoid">
      <Documentation short_help="A closed, optionally bumpy triangulated ellipsoid (synthetic skull or cavity surface)."
                     long_help="Subdivided icosahedron mapped onto an ellipsoid, with optional bumps; cell array Materials.">
        A closed triangulated ellipsoid made from a subdivided icosahedron (20 x 4^Subdivisions
        triangles), its radius modulated by 1 + Bump Amplitude sin(f x) sin(f y) sin(f z) on
        the unit sphere. Two of them, a bumpy outer one and a smooth inner one, make a
        synthetic skull and cranial cavity for BioMesh Hex Layer Insertion. The cell array
        Materials holds (outside, inside) labels.
      </Documentation>
      <DoubleVectorProperty name="Center" command="SetCenter" number_of_elements="3" default_values="0 0 0">
        <Documentation>Centre of the ellipsoid (default 0 0 0).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Radii" command="SetRadii" number_of_elements="3" default_values="10 8 7">
        <DoubleRangeDomain name="range" min="0 0 0"/>
        <Documentation>Semi-axes along x, y and z (default 10 8 7).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BumpAmplitude" command="SetBumpAmplitude" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-0.9" max="0.9"/>
        <Documentation>Relative height of the bumps, in (-0.9, 0.9) (default 0: a smooth ellipsoid).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BumpFrequency" command="SetBumpFrequency" number_of_elements="1" default_values="3">
        <Documentation>Frequency f of the bumps on the unit sphere (default 3).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Subdivisions" command="SetSubdivisions" number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="0" max="8"/>
        <Documentation>Subdivisions of the icosahedron: 20 x 4^n triangles (default 4: 5120).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InsideLabel" command="SetInsideLabel" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <Documentation>Material inside (default 1).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutsideLabel" command="SetOutsideLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Material outside (default 0).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
