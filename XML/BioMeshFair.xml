<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshFair" class="vtkBioMeshFair" label="BioMesh Fair">
      <Documentation short_help="Taubin fairing of a multi-material surface that keeps the partition."
                     long_help="Smooths stair-step surfaces without shrinking them, moving junction curves along themselves.">
        Taubin lambda|mu smoothing (a low-pass filter: a positive step then a negative step, so
        volumes do not shrink) of a surface with the cell array Materials. Sheet vertices move
        with their sheet neighbours, junction-curve vertices (where three or more materials
        meet) along their curve, corners and pinned points stay. Moves that would make
        triangles intersect are undone. Adds the point array VertexKind (0 sheet, 1 curve,
        2 corner).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A multi-material surface with the cell array Materials.</Documentation>
      </InputProperty>
      <IntVectorProperty name="NumberOfIterations" command="SetNumberOfIterations" number_of_elements="1" default_values="30">
        <IntRangeDomain name="range" min="0" max="500"/>
        <Documentation>Number of lambda|mu step pairs (default 30).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Weighting" command="SetWeighting" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Uniform"/>
          <Entry value="1" text="Cotangent (Desbrun)"/>
        </EnumerationDomain>
        <Documentation>Edge weights: equal (umbrella operator, default) or Desbrun's
        curvature-normal cotangent weights recomputed each step.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Lambda" command="SetLambda" number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Positive (shrinking) step factor, in (0, 1) (default 0.5).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PassBand" command="SetPassBand" number_of_elements="1" default_values="0.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.001" max="1"/>
        <Documentation>Pass-band frequency k = 1/lambda + 1/mu (default 0.1); smaller keeps
        less detail.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mu" command="SetMu" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Explicit negative step factor (below -lambda); 0 (default) derives it
        from the pass band.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SmoothCurves" command="SetSmoothCurves" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Move junction-curve vertices along their curves (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreventIntersections" command="SetPreventIntersections" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Undo moves that make triangles intersect (default on).</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="PinnedPoints" command="AddPinnedPoint" clean_command="RemoveAllPinnedPoints"
                            repeat_command="1" number_of_elements_per_command="1" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Point ids that never move (e.g. electrode positions). Empty by default.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="PinnedArrayName" command="SetPinnedArrayName" number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Name of a point array; points where it is non-zero never move. Empty
        (default): none.</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Smoothing">
        <Property name="NumberOfIterations"/>
        <Property name="Weighting"/>
        <Property name="Lambda"/>
        <Property name="PassBand"/>
        <Property name="Mu"/>
      </PropertyGroup>
      <PropertyGroup label="Constraints">
        <Property name="SmoothCurves"/>
        <Property name="PreventIntersections"/>
        <Property name="PinnedPoints"/>
        <Property name="PinnedArrayName"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
