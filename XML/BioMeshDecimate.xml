<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="BioMeshDecimate" class="vtkBioMeshDecimate" label="BioMesh Decimate">
      <Documentation short_help="Topology-preserving quadric decimation of a multi-material surface."
                     long_help="Garland-Heckbert edge collapses that keep junction curves, corners, sheets and Materials.">
        Quadric edge-collapse decimation (Garland and Heckbert) of a surface with the cell array
        Materials that keeps the partition intact: corners stay, junction-curve vertices only
        slide along their curve, sheet vertices collapse within their sheet to the
        volume-preserving optimum. Collapses that would change topology, flip a normal, create
        a thin triangle or an intersection are refused. Output keeps Materials and adds
        VertexKind.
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
      <DoubleVectorProperty name="TargetReduction" command="SetTargetReduction" number_of_elements="1" default_values="0.9">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Fraction of the triangles to remove, in [0, 1) (default 0.9).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumError" command="SetMaximumError" number_of_elements="1" default_values="0">
        <Documentation>Largest quadric error as a distance in the surface's units (mm for a CT
        in mm); 0 (default): twice the median edge length (two voxels on stair-step surfaces);
        negative: no bound.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumAngle" command="SetMinimumAngle" number_of_elements="1" default_values="15">
        <DoubleRangeDomain name="range" min="0" max="60"/>
        <Documentation>No collapse may create a triangle with an angle below this, in degrees
        ([0, 60), default 15); thin triangles left by the input are flipped or collapsed away.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FinishAngle" command="SetFinishAngle" number_of_elements="1" default_values="22" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="60"/>
        <Documentation>A last clean-up after the relaxation: triangles with an angle below this
        (degrees in [0, 60), default 22) get an edge flip or a collapse of their shortest edge, so that
        TetGen has fewer thin triangles to stand tets on. 0 turns it off.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumEdge" command="SetMaximumEdge" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Longest edge a collapse may create, as a multiple of the median input
        edge (one voxel on stair-step surfaces); 0 (default): no bound.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ThicknessFactor" command="SetThicknessFactor" number_of_elements="1" default_values="2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Thickness sizing: no collapse may lengthen an edge beyond this multiple
        of the local thickness of the material layer, the distance across it to the nearest
        facing sheet, so that thin layers keep triangles no larger than about twice their
        thickness (tets across them are otherwise flat). 0 turns it off; otherwise in [0.5, 1e6]. Default 2.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumNormalChange" command="SetMaximumNormalChange" number_of_elements="1" default_values="60" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>Largest change of a face normal one collapse may cause, degrees in (0, 180] (default 60).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PreserveVolume" command="SetPreserveVolume" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Volume-preserving vertex placement (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreserveBoundary" command="SetPreserveBoundary" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Keep the boundary of an open surface fixed (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreventIntersections" command="SetPreventIntersections" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Refuse collapses whose triangles would intersect others (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FlipEdges" command="SetFlipEdges" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Flip edges afterwards where that raises the smaller angle (default on).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Blocks" command="SetBlocks" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="64"/>
        <Documentation>Blocks decimated in parallel, then one pass over their seams: the
        triangles are cut into this many slabs of about equal count across the axis with the
        most voxels (by the VoxelSpacing field array that Stair-step surface and Surface nets
        write and Fair passes on; the longest axis without it) ([0, 64]). 0 (default): one block under 100,000 triangles, else two per 800,000
        triangles begun, at most 8; 1: serial. The mesh depends on the block count, never on the thread
        count.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="PinnedPoints" command="AddPinnedPoint" clean_command="RemoveAllPinnedPoints"
                            repeat_command="1" number_of_elements_per_command="1" number_of_elements="0" panel_visibility="advanced">
        <Documentation>Point ids that are never removed or moved. Empty by default.</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="PinnedArrayName" command="SetPinnedArrayName" number_of_elements="1" default_values="" panel_visibility="advanced">
        <Documentation>Name of a point array; points where it is non-zero are kept. Empty
        (default): none.</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Target">
        <Property name="TargetReduction"/>
        <Property name="MaximumError"/>
        <Property name="MinimumAngle"/>
        <Property name="FinishAngle"/>
        <Property name="MaximumEdge"/>
        <Property name="ThicknessFactor"/>
        <Property name="Blocks"/>
      </PropertyGroup>
      <PropertyGroup label="Guarantees">
        <Property name="MaximumNormalChange"/>
        <Property name="PreserveVolume"/>
        <Property name="PreserveBoundary"/>
        <Property name="PreventIntersections"/>
        <Property name="FlipEdges"/>
      </PropertyGroup>
      <PropertyGroup label="Fixed points">
        <Property name="PinnedPoints"/>
        <Property name="PinnedArrayName"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="BioMesh3D"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
