<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshEditSurface" class="vtkBioMeshEditSurface" label="BioMesh Edit Surface">
      <Documentation short_help="Hand-editing of multi-material surfaces: delete, add, merge, clean, orient."
                     long_help="The repair tools for when everything else fails.">
        Edits a surface with the cell array Materials, in this order: deletes cells by id, adds
        triangles given as point ids with the two material labels, merges points closer than
        the tolerance, drops degenerate and duplicate triangles, orients every material's
        boundary consistently, and drops unused points.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A surface with the cell array Materials.</Documentation>
      </InputProperty>
      <IdTypeVectorProperty name="DeleteCells" command="AddDeleteCell" clean_command="RemoveAllDeleteCells"
                            repeat_command="1" number_of_elements_per_command="1" number_of_elements="0">
        <Documentation>Ids of the cells to delete (after quads are split into triangles).
        Empty by default.</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="AddTriangles" command="AddTriangle" clean_command="RemoveAllTriangles"
                            repeat_command="1" number_of_elements_per_command="5" number_of_elements="0">
        <Documentation>Triangles to add, five numbers each: three point ids, then the material
        labels on either side (the normal points from the first label into the second). Empty
        by default.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="MergePoints" command="SetMergePoints" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Merge coincident points (default on).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MergeTolerance" command="SetMergeTolerance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Points closer than this are merged; 0 (default): exact duplicates only.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RemoveDegenerate" command="SetRemoveDegenerate" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Drop degenerate and duplicate triangles (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Orient" command="SetOrient" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Orient every material's boundary consistently (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RemoveUnusedPoints" command="SetRemoveUnusedPoints" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Drop points that no triangle uses (default on).</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Edits">
        <Property name="DeleteCells"/>
        <Property name="AddTriangles"/>
      </PropertyGroup>
      <PropertyGroup label="Cleanup">
        <Property name="MergePoints"/>
        <Property name="MergeTolerance"/>
        <Property name="RemoveDegenerate"/>
        <Property name="Orient"/>
        <Property name="RemoveUnusedPoints"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
