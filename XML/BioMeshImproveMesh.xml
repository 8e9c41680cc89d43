<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshImproveMesh" class="vtkBioMeshImproveMesh" label="BioMesh Improve Mesh">
      <Documentation short_help="Improves tet and hex meshes: smoothing, untangling, shape optimisation, flips."
                     long_help="Mesquite-style node optimisation and Klingner-Shewchuk style topological improvement.">
        Improves a tetrahedral or hexahedral mesh with the cell array Material. Laplacian moves
        nodes to the average of their neighbours (fast, can invert cells); Smart Laplacian only
        where the worst cell around does not get worse; Untangle removes inverted cells; Shape
        minimises the inverse mean ratio (never inverts); Full untangles, then interleaves shape
        optimisation with flips and vertex insertion (tets). Boundary and interface nodes stay
        on their surface; pinned points never move; Material is unchanged.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A tet or hex mesh, e.g. from BioMesh Tetrahedralize.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Method" command="SetMethod" number_of_elements="1" default_values="4">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Laplacian"/>
          <Entry value="1" text="Smart Laplacian"/>
          <Entry value="2" text="Untangle"/>
          <Entry value="3" text="Shape (inverse mean ratio)"/>
          <Entry value="4" text="Full (untangle, shape, flips)"/>
        </EnumerationDomain>
        <Documentation>The improvement method (default Full).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfIterations" command="SetNumberOfIterations" number_of_elements="1" default_values="20">
        <IntRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Number of sweeps over the nodes (default 20).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Topological" command="SetTopological" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Tets, Full method: edge removal, 2-3 flips and vertex insertion
        interleaved with the smoothing (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SurfaceNodes" command="SetSurfaceNodes" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Fixed"/>
          <Entry value="1" text="Slide on the surface"/>
        </EnumerationDomain>
        <Documentation>Boundary and interface nodes: fixed, or sliding on the input surface
        (default; nodes on junction curves and creases stay fixed).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CreaseAngle" command="SetCreaseAngle" number_of_elements="1" default_values="10" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="90"/>
        <Documentation>Surface nodes whose faces turn by more than this many degrees stay
        fixed (default 10).</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="PinnedPoints" command="AddPinnedPoint" clean_command="RemoveAllPinnedPoints"
                            repeat_command="1" number_of_elements_per_command="1" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Point ids that never move (e.g. electrodes). Empty by default.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="PinnedArrayName" command="SetPinnedArrayName" number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Name of a point array whose non-zero points never move (default none).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Materials" command="AddMaterial" clean_command="RemoveAllMaterials"
                         repeat_command="1" number_of_elements_per_command="1" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Improve only cells of these materials; empty (default): all.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Method">
        <Property name="Method"/>
        <Property name="NumberOfIterations"/>
        <Property name="Topological"/>
      </PropertyGroup>
      <PropertyGroup label="Boundary and fixed nodes">
        <Property name="SurfaceNodes"/>
        <Property name="CreaseAngle"/>
        <Property name="PinnedPoints"/>
        <Property name="PinnedArrayName"/>
        <Property name="Materials"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
