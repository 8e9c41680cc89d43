<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshTetrahedralize" class="vtkBioMeshTetrahedralize" label="BioMesh Tetrahedralize">
      <Documentation short_help="Multi-material surface to a conforming tet mesh with TetGen."
                     long_help="TetGen constrained Delaunay tetrahedralization with one region per connected component of each material.">
        Tetrahedralizes the space enclosed by a multi-material surface (cell array Materials)
        with TetGen 1.5. Regions are found automatically, one seed per connected component of
        each material; enclosed background pockets stay empty. The output has the int cell
        array Material with the original label values. TetGen runs in a child process, so a
        TetGen failure is reported as an error naming the faces and location instead of
        stopping ParaView. TetGen is AGPL-3.0 licensed.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="cell" number_of_components="2"/>
        <Documentation>A closed multi-material surface with the cell array Materials.</Documentation>
      </InputProperty>
      <InputProperty name="ExtraPointsInput" label="Extra Points" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional: points to insert as mesh nodes (e.g. electrode positions).</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="RadiusEdgeRatio" command="SetRadiusEdgeRatio" number_of_elements="1" default_values="1.414">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Quality bound (TetGen -q): refine until every tet's circumradius to
        shortest edge ratio is at most this, in [0, 100]. 0 turns quality refinement off. Default 1.414.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinDihedralAngle" command="SetMinDihedralAngle" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="70"/>
        <Documentation>Minimum dihedral angle bound in degrees, in [0, 70) (TetGen -q ratio/angle). 0
        (default) keeps TetGen's own bound.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxVolume" command="SetMaxVolume" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Maximum tet volume for every material (TetGen -a), in the surface's units
        cubed (mm^3 for a CT in mm). 0 (default): no bound.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="InteriorEdgeFactor" command="SetInteriorEdgeFactor" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>When Max Volume is 0: tets are bounded by the volume of a regular tet
        whose edge is this factor times the surface's mean edge length, so that the inside is
        meshed at about the surface's resolution (better shapes than letting TetGen grade up to
        organ size, for about twice the tets). In [0, 1000]; default 0 (off); 1.6 suits decimated or remeshed
        surfaces (the command line uses it there). On a stair-step surface the mean edge is a
        voxel, so any factor meshes the whole inside at voxel size.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InteriorLattice" command="SetInteriorLattice" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Seed the inside with a body-centred cubic lattice of points wherever
        one global volume bound (Max Volume or Interior Edge Factor) sets the size and no
        per-material sizes or bounds are set. The lattice's tets are well shaped (dihedral
        angles of 60 and 90 degrees) and TetGen refines only the layer along the surface: on a
        25 M-voxel liver about half the improvement's time, and an average scaled Jacobian of
        0.87 instead of 0.72 after improvement. Default on.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LatticeSpacing" command="SetLatticeSpacing" number_of_elements="1" default_values="0.95" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.05" max="10"/>
        <Documentation>Lattice cube edge as a multiple of the edge of the regular tet whose
        volume is the bound. Default 0.95 (the lattice's tets have 0.6 of the bound's
        volume).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LatticeClearance" command="SetLatticeClearance" number_of_elements="1" default_values="0.8" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.25" max="10"/>
        <Documentation>Lattice points closer than this multiple of the lattice spacing to a
        boundary or interface face are dropped (TetGen fills that layer). Default 0.8.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaterialMaxVolumes" command="SetMaterialMaxVolume" clean_command="RemoveAllMaterialMaxVolumes"
                            repeat_command="1" number_of_elements_per_command="2" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Pairs (label, maximum tet volume) overriding Max Volume for single
        materials, e.g. a finer heart. Empty by default.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="KeepBoundary" command="SetKeepBoundary" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Keep the input surface unsplit (TetGen -Y): the mesh's boundary and
        interfaces are exactly the input triangles. Default off; turn it on for decimated
        surfaces, whose large triangles TetGen's refinement would otherwise split again
        (several times more tets).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BackgroundLabel" command="SetBackgroundLabel" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Label of empty space: regions carrying it stay unmeshed. Default 0.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ExtraPoints" command="AddExtraPoint" clean_command="RemoveAllExtraPoints"
                            repeat_command="1" number_of_elements_per_command="3" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Points (x y z) to insert as mesh nodes (TetGen -i), e.g. electrode
        positions. Empty by default.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Electrodes" command="AddElectrode" clean_command="RemoveAllElectrodes"
                            repeat_command="1" number_of_elements_per_command="5" number_of_elements="0">
        <Documentation>Electrodes, five numbers each: position x y z, radius and target edge
        length. The position becomes a mesh node; every tet with a node inside the sphere gets
        edges no longer than the size; outside, the size grows by the gradation. Empty by
        default.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaterialSizes" command="SetMaterialSize" clean_command="RemoveAllMaterialSizes"
                            repeat_command="1" number_of_elements_per_command="2" number_of_elements="0">
        <Documentation>Pairs (label, target edge length): that material's tets are refined to
        about the size, graded into the neighbouring materials by the gradation. Empty by
        default.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gradation" command="SetGradation" number_of_elements="1" default_values="1.3">
        <DoubleRangeDomain name="range" min="1" max="10"/>
        <Documentation>How fast the electrode and material sizes grow away from where they are
        set: by (gradation - 1) per unit of distance, in (1, 10] (default 1.3).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="RunInChildProcess" command="SetRunInChildProcess" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Run TetGen in a child process (default on), so that a TetGen crash on a
        bad surface cannot take ParaView down. Turn off only for debugging.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeLimit" command="SetTimeLimit" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Wall-clock limit per TetGen run in seconds; 0 (default): none.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MemoryLimitMB" command="SetMemoryLimitMB" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Memory limit of the TetGen child process in MiB; 0 (default): none.</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Element size and quality">
        <Property name="RadiusEdgeRatio"/>
        <Property name="MinDihedralAngle"/>
        <Property name="MaxVolume"/>
        <Property name="InteriorEdgeFactor"/>
        <Property name="InteriorLattice"/>
        <Property name="LatticeSpacing"/>
        <Property name="LatticeClearance"/>
        <Property name="MaterialMaxVolumes"/>
      </PropertyGroup>
      <PropertyGroup label="Boundary, background and extra points">
        <Property name="KeepBoundary"/>
        <Property name="BackgroundLabel"/>
        <Property name="ExtraPoints"/>
      </PropertyGroup>
      <PropertyGroup label="Electrodes">
        <Property name="Electrodes"/>
        <Property name="MaterialSizes"/>
        <Property name="Gradation"/>
      </PropertyGroup>
      <PropertyGroup label="TetGen process">
        <Property name="RunInChildProcess"/>
        <Property name="TimeLimit"/>
        <Property name="MemoryLimitMB"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
