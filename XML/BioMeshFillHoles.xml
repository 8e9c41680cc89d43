<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshFillHoles" class="vtkBioMeshFillHoles" label="BioMesh Fill Holes">
      <Documentation short_help="Fills holes of a multi-material surface with fair patches."
                     long_help="Liepa's minimum-weight triangulation, refinement and fairing of every boundary loop.">
        Closes every hole (boundary loop where a material's boundary is open) with Liepa's
        method: the flattest, then smallest-area triangulation of the loop, refined to the
        density around it and faired so that the patch blends in. Patches take the material
        pair of the faces around the hole. The cell array Patch marks the new triangles.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Documentation>A surface with the cell array Materials and holes in it.</Documentation>
      </InputProperty>
      <IntVectorProperty name="MaximumHoleEdges" command="SetMaximumHoleEdges" number_of_elements="1" default_values="500">
        <IntRangeDomain name="range" min="3" max="100000"/>
        <Documentation>Holes with more boundary edges than this are left open (default 500;
        the triangulation costs the cube of the edge count).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Refine" command="SetRefine" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Refine each patch to the edge lengths around its hole (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FairPatch" command="SetFairPatch" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Fair the new points of each patch (thin plate; default on).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
