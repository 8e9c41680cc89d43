<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshRefineHex" class="vtkBioMeshRefineHex" label="BioMesh Refine Hex">
      <Documentation short_help="Conformal refinement of marked hexes: convex 27:1 templates or node-based dicing."
                     long_help="The BioMesh3D paper's two hex refinement schemes and its rule for choosing between them.">
        Refines the marked hexahedra (a cell array, materials, spheres around points) without
        hanging nodes. Convex: the marked region is grown until every hex's marked corners
        form a template configuration, then marked hexes split 27:1 and transition templates
        join them to the rest. Node: the one-node template applied recursively at each marked
        corner; no growth, so thin marks (a wire electrode) stay thin, with less regular hexes.
        Automatic takes Convex when the grown region is less than twice the marked one.
        Material and the other cell arrays are carried to the children.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>A hexahedral mesh with the cell array Material, e.g. from BioMesh Hex From Labels.</Documentation>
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
        <IntRangeDomain name="range" min="0" max="4"/>
        <Documentation>Refinement levels (default 1). Each level splits marked hexes again.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Scheme" command="SetScheme" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic"/>
          <Entry value="1" text="Convex (27:1 templates)"/>
          <Entry value="2" text="Node (one-node template)"/>
        </EnumerationDomain>
        <Documentation>The refinement scheme (default Automatic: Convex when growing the marks
        to a convex region less than doubles them, else Node).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Smooth" command="SetSmooth" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Run the mesh improvement (untangle, shape optimisation) on the refined
        mesh, boundary and interface nodes sliding on their surfaces (default off).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
