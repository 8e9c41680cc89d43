<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshRemesh" class="vtkBioMeshRemesh" label="BioMesh Remesh">
      <Documentation short_help="Adaptive isotropic remeshing of a multi-material surface, partition kept."
                     long_help="Botsch-Kobbelt remeshing of every sheet, junction curves resampled as curves, corners kept.">
        Remeshes a surface with the cell array Materials (from BioMesh Surface Nets, BioMesh
        Stair-Step Surface + BioMesh Fair, ...) towards equilateral triangles of the target edge
        length: edges longer than 4/3 of the target are split, shorter than 4/5 collapsed, edges
        flipped towards valence 6, vertices relaxed tangentially and projected back onto the
        input. Sheet vertices stay on their own interface, junction-curve vertices on their
        curve, corners and pinned points stay. Every pass is checked for intersections and redone
        with the vertices there frozen, so the result stays a valid partition for BioMesh
        Tetrahedralize.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A triangle surface with the cell array Materials.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="TargetEdgeLength" command="SetTargetEdgeLength" number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Target edge length (above 0) in the units of the input (2 voxels of a unit-spacing
        image by default).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Adaptivity" command="SetAdaptivity" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>0 (default): uniform target. Above 0: the local target follows the
        curvature, sqrt(6 e / k - 3 e^2) with tolerance e = Adaptivity x target (Dunyach et al.),
        clamped to the minimum and maximum edge lengths.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumEdgeLength" command="SetMinimumEdgeLength" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Smallest local target in adaptive mode; 0 (default): a quarter of the target.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumEdgeLength" command="SetMaximumEdgeLength" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Largest local target in adaptive mode; 0 (default): four times the target.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfIterations" command="SetNumberOfIterations" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Rounds of split, collapse, flip and relaxation, 0-1000. Default 8.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="PinnedPoints" command="AddPinnedPoint" clean_command="RemoveAllPinnedPoints"
                            repeat_command="1" number_of_elements_per_command="1" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Point ids that survive unmoved (e.g. electrode positions). Empty by default.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="PinnedArrayName" command="SetPinnedArrayName" number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Name of a point array; points where it is non-zero survive unmoved. Empty
        (default): none.</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Sizing">
        <Property name="TargetEdgeLength"/>
        <Property name="Adaptivity"/>
        <Property name="MinimumEdgeLength"/>
        <Property name="MaximumEdgeLength"/>
        <Property name="NumberOfIterations"/>
        <Property name="PinnedPoints"/>
        <Property name="PinnedArrayName"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
