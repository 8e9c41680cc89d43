<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshRefineTet" class="vtkBioMeshRefineTet" label="BioMesh Refine Tet">
      <Documentation short_help="Conforming refinement of marked tets by longest-edge bisection."
                     long_help="Rivara longest-edge bisection with propagation: no hanging nodes, interfaces and volumes kept.">
        Refines the marked tetrahedra (a cell array, materials, spheres around points) by
        longest-edge bisection with propagation: every tet around a split edge is split too,
        so the mesh stays conforming; new nodes are edge midpoints, so material interfaces,
        the boundary and every material's volume stay exactly as they were. Material and the
        other cell arrays are carried to the children.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A tetrahedral mesh with the cell array Material, e.g. from BioMesh Tetrahedralize.</Documentation>
      </InputProperty>
      <StringVectorProperty name="MarkArrayName" command="SetMarkArrayName" number_of_elements="1" default_values="">
        <Documentation>Name of a cell array whose non-zero cells are refined (default empty:
        none; a plain text field, so that no array is picked by default).</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Materials" command="AddMaterial" clean_command="RemoveAllMaterials"
                         repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Refine the cells of these materials (default none).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Spheres" command="AddSphere" clean_command="RemoveAllSpheres"
                            repeat_command="1" number_of_elements_per_command="4" number_of_elements="0">
        <Documentation>Refine around these spheres, four numbers each: centre x, y, z and
        radius (e.g. electrode positions; default none). A cell is refined when a node or its
        centre lies inside.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfLevels" command="SetNumberOfLevels" number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="0" max="8"/>
        <Documentation>Refinement levels (default 1). Each level halves the longest edge of the marked tets: their pieces are bisected until no edge is longer than half the tet's longest edge.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
