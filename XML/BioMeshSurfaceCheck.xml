<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshSurfaceCheck" class="vtkBioMeshSurfaceCheck" label="BioMesh Surface Check">
      <Documentation short_help="Finds what would make TetGen fail, and shows where."
                     long_help="Intersecting triangles, holes, bad non-manifold edges, degenerate and duplicate triangles.">
        Checks a multi-material surface before tetrahedralization: intersecting triangles
        (uniform-grid search, a million triangles in seconds), holes (open material
        boundaries), non-manifold edges that are not junction curves, degenerate and duplicate
        triangles. Output 1 marks every problem with cell arrays (colour by Problem or
        Intersections), output 2 is a summary table, output 3 the problem edges as lines.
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
      <IntVectorProperty name="CheckIntersections" command="SetCheckIntersections" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Look for intersecting triangles, the expensive check (default on).</Documentation>
      </IntVectorProperty>
      <OutputPort name="Surface" index="0"/>
      <OutputPort name="Summary" index="1"/>
      <OutputPort name="Problem Edges" index="2"/>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
        <View type="SpreadSheetView" port="1"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
