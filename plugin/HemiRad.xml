<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HemisphereRadiosity" class="vtkHemisphereRadiosity" label="Hemisphere Radiosity">
      <Documentation
        long_help="Diffuse global illumination (radiosity) of a polygonal surface by Monte Carlo ray shooting."
        short_help="Monte Carlo radiosity on polygonal meshes.">
        Computes the radiosity (W/m^2 when coordinates are in metres) of every polygon of the
        input by stochastic Jacobi ray shooting. Materials come from cell arrays of 1 (grey) or
        3 (RGB) components: Reflectance in [0, 1) and Emission (emitted exitance, W/m^2).
        Patches are one-sided: they emit and receive on the side of their normal. Output port 0
        carries Radiosity, Irradiance, RadiosityStdError, TransportRays and the materials as cell
        data, and the energy balance as field data; port 1 (Hemispheres) carries hemisphere glyphs.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups"><Group name="sources"/><Group name="filters"/></ProxyGroupDomain>
        <DataTypeDomain name="input_type"><DataType value="vtkDataSet"/></DataTypeDomain>
        <Documentation>A polygonal surface (vtkPolyData), or any other dataset (unstructured
          grid, image, ...), whose outer surface is then used (as Extract Surface would give it,
          each polygon with the cell data of the cell it bounds). Vertex and line cells are
          ignored, with one warning.</Documentation>
      </InputProperty>
      <OutputPort name="Radiosity" index="0"/>
      <OutputPort name="Hemispheres" index="1"/>
      <OutputPort name="ViewFactors" index="2"/>

      <IntVectorProperty name="Strategy" command="SetStrategy" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Uniform"/>
          <Entry value="1" text="LocalDensity"/>
          <Entry value="2" text="GlobalDensity"/>
          <Entry value="3" text="GlobalDensityDynamic"/>
          <Entry value="4" text="VisibleSurface"/>
          <Entry value="5" text="VisibleSurfaceNeighbours"/>
          <Entry value="6" text="VisibleSurfaceDynamic"/>
          <Entry value="7" text="Auto"/>
        </EnumerationDomain>
        <Documentation>How each patch's rays are spread over its hemisphere. Uniform (default):
          plain cosine-weighted directions, which measured best on every bench scene once
          combined with Sobol points and bidirectional transfers (bench/RESULTS.md). LocalDensity: the hemisphere is split into spherical
          triangles scored by the number of patches their vertex probe rays cross. GlobalDensity:
          scored by the number of patch centroids inside each triangle's pyramid (no probe rays).
          VisibleSurface: triangles are split while their vertex probes see different surfaces,
          then every leaf gets the same rays; VisibleSurfaceNeighbours splits a triangle whose
          surface (seen at its centre) differs from an edge neighbour's. Auto: five pilot
          rays per patch; a patch whose pilot meets patches 16x apart in area is subdivided as
          by VisibleSurface with rays spread by importance (denser towards small patches, fewer
          into the sky); every other patch keeps plain cosine sampling, so a
          closed scene costs Uniform plus five rays a patch. Auto's probes take at most 1/16 of
          a patch's mean share of Rays (none below 160 rays a patch: then it is Uniform). The Dynamic variants also steer each iteration's
          rays by how many distinct patches each region's rays reached in the previous one. All
          are unbiased; they differ in noise and in probe-ray cost.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Subdivision" command="SetSubdivision" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Regular"/>
          <Entry value="1" text="Adaptive"/>
        </EnumerationDomain>
        <Documentation>Regular: every spherical triangle is split down to MaxLevel and rays follow
          the criterion's score. Adaptive: only triangles that meet the criterion are split
          (LocalDensity: density above DensityThreshold), then equal rays per leaf.
          VisibleSurface is always adaptive. Ignored by Uniform.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Allocation" command="SetAllocation" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Projected"/>
          <Entry value="1" text="PerLeaf"/>
        </EnumerationDomain>
        <Documentation>How the spherical triangles' ray shares meet the cosine. Projected: each
          share (equal per leaf, or by score) is multiplied by the triangle's mean cosine, so the
          thin triangles along the horizon, which carry little power, get rays in proportion.
          PerLeaf: the paper's rule as written, whatever the cosine. Both are unbiased; they
          differ in noise. Ignored by Uniform.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MaxLevel" command="SetMaxLevel" number_of_elements="1" default_values="3">
        <IntRangeDomain name="range" min="0" max="8"/>
        <Documentation>Deepest subdivision level (0: the four initial spherical triangles; each
          level splits a triangle into 4). Probe rays per patch grow up to 4 times per level.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="UniformFraction" command="SetUniformFraction" number_of_elements="1" default_values="0.2">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Fraction of each patch's rays spread over the spherical triangles by
          projected solid angle, as plain cosine sampling would (section 4 of the paper), so no
          region starves; the rest follows the visual complexity.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DensityThreshold" command="SetDensityThreshold" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1e9"/>
        <Documentation>LocalDensity with Adaptive subdivision: a spherical triangle whose mean
          density (patches crossed by its vertex probe rays) exceeds this is split.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="PointSet" command="SetPointSet" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="PseudoRandom"/>
          <Entry value="1" text="Sobol"/>
        </EnumerationDomain>
        <Documentation>Where the rays' origins and directions come from. PseudoRandom: independent
          points (Philox), the textbook baseline. Sobol (default): Owen-scrambled Sobol' points (randomised quasi-Monte Carlo): each
          patch's rays of an iteration fill its area and hemisphere evenly, with a fresh scramble
          per batch, iteration and patch, so the result stays unbiased and RadiosityStdError an
          honest error bar.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Estimator" command="SetEstimator" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Shooting"/>
          <Entry value="1" text="Bidirectional"/>
        </EnumerationDomain>
        <Documentation>How traced rays become received power. Shooting: a ray's power is received
          where it lands (stochastic Jacobi shooting), the textbook baseline. Bidirectional (default): a ray between two patches
          also brings the unshot power of the patch it reaches back to the patch it left, the two
          weighted so that the estimate stays unbiased (multiple importance sampling of lines);
          energy is then conserved in expectation, and the field GatheringSurplusPower shows by
          how much this solve's gathering differed from what shooting held back.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="DirectLight" command="SetDirectLight" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Half of each batch's first shot as next-event rays: from a point on a
          receiving patch to a point on the emitters (chosen by power), weighted against the
          emitters' own rays by multiple importance sampling, so the estimate stays unbiased.
          Less noise in the direct light where emitters are small (on by default; it changes
          nothing where every patch emits).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ControlVariate" command="SetControlVariate" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>A control variate: each iteration takes out of every patch's unshot power
          a field, its radiosity capped at a constant (the area-weighted 75th percentile), shoots
          the rest and gathers the field: each patch's own rays bring back, by reciprocity, the
          field of what they meet. Unbiased, never negative, open scenes included (nothing
          assumes the scene is closed); exact in a closed enclosure of uniform radiosity. On by
          default: 1.3-5x fewer rays for the same error on the bench scenes, on top of the
          other defaults.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="Rays" command="SetRays" number_of_elements="1" default_values="1000000" panel_widget="hemirad_ids">
        <IntRangeDomain name="range" min="1" max="4611686018427387904"/>
        <Documentation>Rays of the whole solve, at most 2^62: the transport rays and the
          strategy's hemisphere probe rays (at most half) come out of this budget. The error of
          Radiosity falls like 1/sqrt(Rays) or faster; the run time grows linearly with it. With
          TargetError set, the most rays the solve may spend.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="TargetError" command="SetTargetError" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Ask for an accuracy instead of a ray count: the area-weighted relative RMS
          error of Radiosity to reach (0.02 for 2%), as estimated from the spread of independent
          batches (the EstimatedError field). Batches are added until it is reached; Rays is then
          the most the solve may spend, and a warning says so if that stopped it first. 0: off,
          the solve spends Rays.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ConvergenceThreshold" command="SetConvergenceThreshold" number_of_elements="1" default_values="0.001">
        <DoubleRangeDomain name="range" min="0" max="0.999"/>
        <Documentation>Stop shooting when the power still to be shot falls below this fraction of
          the emitted power (dimensionless). The radiosity misses about that fraction of the
          reflected light.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxIterations" command="SetMaxIterations" number_of_elements="1" default_values="1000" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16777215"/>
        <Documentation>Upper bound on shooting iterations (bounces) of each batch.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="0" panel_widget="hemirad_ids">
        <IntRangeDomain name="range" min="0" max="9223372036854775807"/>
        <Documentation>Seed of the random streams. The same seed gives bitwise-identical results
          on any number of threads; different seeds give independent estimates.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="Batches" command="SetBatches" number_of_elements="1" default_values="8" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2" max="64"/>
        <Documentation>The ray budget is split into this many independent solves; their mean is
          the result and their spread gives RadiosityStdError (W/m^2).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Worker threads for ray tracing; 0 uses every core. The result does not
          depend on it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TwoSided" command="SetTwoSided" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Off: a patch emits and receives on the side of its normal only, and light
          reaching a back face is absorbed (counted in BackFacePower). On: every patch is a thin
          sheet; both faces emit Emission and receive, and reflected light leaves both faces.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="ReflectanceArrayName" command="SetReflectanceArrayName" number_of_elements="1" default_values="Reflectance">
        <Documentation>Cell array with the diffuse reflectance (1 or 3 components, each in [0, 1)).
          When the input has no cell array of the default name, Reflectance, every patch gets
          DefaultReflectance; another name that no cell array has is an error.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="EmissionArrayName" command="SetEmissionArrayName" number_of_elements="1" default_values="Emission">
        <Documentation>Cell array with the emitted exitance (W/m^2, 1 or 3 components, finite and
          >= 0). When the default name, Emission, is absent nothing emits and the result is zero;
          another name that no cell array has is an error.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="TemperatureArrayName" command="SetTemperatureArrayName" number_of_elements="1" default_values="Temperature">
        <Documentation>Grey-body mode: cell array of surface temperatures (K, 1 component,
          finite and >= 0). When present, each cell emits Emissivity sigma T^4 and reflects
          1 - Emissivity (no Emission or Reflectance array may be given then), and the output has
          NetRadiativeFlux (W/m^2, positive leaving the surface) and, in field data, the net power
          of each surface (SurfaceNetPower, by NetPowerSurfaceId). A name other than the default
          that no cell array has is an error.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="EmissivityArrayName" command="SetEmissivityArrayName" number_of_elements="1" default_values="Emissivity">
        <Documentation>Grey-body mode: cell array of emissivities in (0, 1] (1 component); with
          the default name absent, every cell with a temperature is black (emissivity 1); another
          name that no cell array has is an error.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="SurfaceIdArrayName" command="SetSurfaceIdArrayName" number_of_elements="1" default_values="SurfaceId" panel_visibility="advanced">
        <Documentation>Integer cell array grouping patches into surfaces (used by VisibleSurface);
          when absent, edge-connected patches with equal materials and normals within 1 degree
          form one surface. A name other than the default that no cell array has is an
          error.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="DefaultReflectance" command="SetDefaultReflectance" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="0.999"/>
        <Documentation>Reflectance (grey, dimensionless) of every patch when the input has no
          reflectance array.</Documentation>
      </DoubleVectorProperty>

      <IdTypeVectorProperty name="GlyphPatchIds" command="SetGlyphPatchId" set_number_command="SetNumberOfGlyphPatchIds" number_of_elements="0" repeat_command="1" use_index="1" number_of_elements_per_command="1" panel_widget="hemirad_ids">
        <Documentation>Input cell ids whose subdivided hemispheres are drawn on the Hemispheres
          output. When empty, the GlyphCount patches with the most leaves are drawn. In the
          properties panel: the ids separated by spaces or commas.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="GlyphCount" command="SetGlyphCount" number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="0" max="100000"/>
        <Documentation>Number of hemispheres drawn when GlyphPatchIds is empty (the most complex
          patches first).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GlyphScale" command="SetGlyphScale" number_of_elements="1" default_values="0.5">
        <DoubleRangeDomain name="range" min="0" max="1e6"/>
        <Documentation>Radius of a hemisphere glyph as a multiple of its patch's size (square root
          of the patch area, in input length units).</Documentation>
      </DoubleVectorProperty>

      <IdTypeVectorProperty name="MemoryLimit" command="SetMemoryLimit" number_of_elements="1" default_values="0" panel_visibility="advanced" panel_widget="hemirad_ids">
        <IntRangeDomain name="range" min="0" max="9223372036854775807"/>
        <Documentation>Memory the solve may use, in MiB. Before the solve the filter estimates,
          conservatively, what it needs (scene and ray-tracing index per triangle, solver state per
          patch and, for every strategy but Uniform, up to 4^(MaxLevel+1) hemisphere leaves per
          patch) and refuses with an error naming the estimate and what would lower it (MaxLevel,
          Adaptive subdivision where the strategy honours it, Uniform, a coarser mesh) when it
          exceeds this. 0: automatic, 3/4 of the physical memory. The estimate is in the field
          data (MemoryEstimate, MiB).</Documentation>
      </IdTypeVectorProperty>

      <DoubleVectorProperty name="Exposure" command="SetExposure" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-30" max="30"/>
        <Documentation>Brightness of the RadiosityColor array, in stops (+1 doubles it, -1
          halves it). RadiosityColor is Radiosity (W/m^2) times 2^Exposure / WhitePoint, clamped
          to [0, 1] and sRGB-encoded into unsigned char RGB: colour the output by RadiosityColor
          with Map Scalars off to see the lit scene as an image would show it.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="WhitePoint" command="SetWhitePoint" number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1e300"/>
        <Documentation>Radiosity (luminance, W/m^2) shown as white in RadiosityColor; brighter
          patches saturate. 0: automatic, the 90th percentile of the luminance of the patches
          that do not emit. Set a value to compare runs with the same colour scale.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="WhiteBalance" command="SetWhiteBalance" number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On: RadiosityColor divides each channel by the emitters' mean colour
          (scaled to luminance 1), so surfaces lit by a yellowish lamp look white, as in the
          classic Cornell box pictures; luminance is unchanged. Off: the light's colour tints
          everything.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SmoothShading" command="SetSmoothShading" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>On: the output also has point data Radiosity and RadiosityColor, the
          area-weighted mean of the patches of one surface (SurfaceId) meeting at each point,
          for interpolated (Gouraud) display; points are duplicated where surfaces or creases
          meet, OriginalPointIds gives each point's input id, the cell data is unchanged. Off:
          flat patches (the input's points, no point data). Colour by the CELLS RadiosityColor
          for flat patches either way.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="CreaseAngle" command="SetCreaseAngle" number_of_elements="1" default_values="30">
        <DoubleRangeDomain name="range" min="0" max="180"/>
        <Documentation>Smooth shading: patches of one surface whose normals differ by more than
          this many degrees do not share their points' values, so a box's edges stay sharp.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="ViewFactors" command="SetViewFactors" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off"/>
          <Entry value="1" text="WithRadiosity"/>
          <Entry value="2" text="Only"/>
        </EnumerationDomain>
        <Documentation>Off, WithRadiosity (after the radiosity solve) or Only (no radiosity
          solve: the Radiosity output has the input's cells with the view-factor arrays alone).
          View factors F_ij (the fraction of patch i's cosine-weighted
          view that first meets the front of patch j), from the rays of the same strategy, point
          set, estimator, batches and seed: the ViewFactors output (a table of input cell ids i,
          j, F and its StdError, for the spreadsheet view or File > Save Data as CSV) and the cell
          arrays ViewFactorRowSum, SkyViewFactor (lines that leave the scene) and
          BackFaceViewFactor. With the Bidirectional estimator A_i F_ij = A_j F_ji holds to
          rounding.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="ViewFactorRaysPerPatch" command="SetViewFactorRaysPerPatch" number_of_elements="1" default_values="4096" panel_widget="hemirad_ids">
        <IntRangeDomain name="range" min="2" max="1099511627776"/>
        <Documentation>Rays each patch traces for its row of view factors; the standard errors
          fall like one over its square root.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="ViewFactorClosure" command="SetViewFactorClosure" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Scale the view factors so that every row sums to 1 - SkyViewFactor -
          BackFaceViewFactor (1 in a closed enclosure), keeping reciprocity (symmetric scaling);
          the largest relative change is in the field data (ViewFactorLargestCorrection).</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="ViewFactorPatchIds" command="SetViewFactorPatchId" set_number_command="SetNumberOfViewFactorPatchIds" number_of_elements="0" repeat_command="1" use_index="1" number_of_elements_per_command="1" panel_visibility="advanced" panel_widget="hemirad_ids">
        <Documentation>Input cell ids whose rows of view factors are computed (empty: every
          cell), for meshes too large for the whole matrix. Rows computed alone come from their
          own rays only, so they are not made reciprocal. In the properties panel: the ids
          separated by spaces or commas.</Documentation>
      </IdTypeVectorProperty>

      <!-- The groups of the settings table (hemirad/settings.h, column group). -->
      <PropertyGroup label="Sampling">
        <Property name="Strategy"/>
        <Property name="Subdivision"/>
        <Property name="Allocation"/>
        <Property name="MaxLevel"/>
        <Property name="UniformFraction"/>
        <Property name="DensityThreshold"/>
        <Property name="PointSet"/>
      </PropertyGroup>
      <PropertyGroup label="Solver">
        <Property name="Estimator"/>
        <Property name="DirectLight"/>
        <Property name="ControlVariate"/>
        <Property name="Rays"/>
        <Property name="TargetError"/>
        <Property name="ConvergenceThreshold"/>
        <Property name="MaxIterations"/>
        <Property name="Seed"/>
        <Property name="Batches"/>
      </PropertyGroup>
      <PropertyGroup label="Materials">
        <Property name="TwoSided"/>
        <Property name="ReflectanceArrayName"/>
        <Property name="EmissionArrayName"/>
        <Property name="TemperatureArrayName"/>
        <Property name="EmissivityArrayName"/>
        <Property name="SurfaceIdArrayName"/>
        <Property name="DefaultReflectance"/>
      </PropertyGroup>
      <PropertyGroup label="Glyphs">
        <Property name="GlyphPatchIds"/>
        <Property name="GlyphCount"/>
        <Property name="GlyphScale"/>
      </PropertyGroup>
      <PropertyGroup label="Color">
        <Property name="Exposure"/>
        <Property name="WhitePoint"/>
        <Property name="WhiteBalance"/>
        <Property name="SmoothShading"/>
        <Property name="CreaseAngle"/>
      </PropertyGroup>
      <PropertyGroup label="Resources">
        <Property name="NumberOfThreads"/>
        <Property name="MemoryLimit"/>
      </PropertyGroup>
      <PropertyGroup label="ViewFactors">
        <Property name="ViewFactors"/>
        <Property name="ViewFactorRaysPerPatch"/>
        <Property name="ViewFactorClosure"/>
        <Property name="ViewFactorPatchIds"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Radiosity"/>
        <!-- Shown unlit, RadiosityColor as it is (vtkRadiosityRepresentation). -->
        <RepresentationType port="0" view="RenderView" type="Radiosity Surface"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="representations">
    <RepresentationProxy name="RadiosityRepresentation" class="vtkRadiosityRepresentation"
      processes="client|renderserver|dataserver" base_proxygroup="representations"
      base_proxyname="SurfaceRepresentation">
      <Documentation>ParaView's Surface representation without lighting (ambient 1, diffuse
        0): a radiosity is the light leaving each surface, and shading it again darkens it.
        Unsigned char RGB arrays (RadiosityColor) are drawn as they are, other arrays
        (Radiosity) through the colour map.</Documentation>
    </RepresentationProxy>
    <Extension name="GeometryRepresentation">
      <Documentation>Adds the Radiosity Surface representation type.</Documentation>
      <RepresentationType subproxy="RadiosityRepresentation" text="Radiosity Surface"
        subtype="Surface"/>
      <SubProxy>
        <Proxy name="RadiosityRepresentation" proxygroup="representations"
          proxyname="RadiosityRepresentation"/>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
        </ShareProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>

  <ProxyGroup name="sources">
    <SourceProxy name="CornellBox" class="vtkCornellBoxSource" label="Cornell Box">
      <Documentation
        long_help="The Cornell box scene in metres with RGB reflectances and the light as emitter."
        short_help="The Cornell box.">
        The Cornell box (Cornell Program of Computer Graphics data), in metres: five walls, the
        light and two blocks, every face subdivided Resolution x Resolution, with cell arrays
        Reflectance, Emission (W/m^2) and SurfaceId ready for Hemisphere Radiosity.
      </Documentation>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="1" default_values="8">
        <IntRangeDomain name="range" min="1" max="1024"/>
        <Documentation>Subdivisions along each edge of every face: 19 x Resolution^2 patches.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LightEmission" command="SetLightEmission" number_of_elements="3" default_values="53.407 37.699 12.566">
        <DoubleRangeDomain name="range" min="0 0 0"/>
        <Documentation>Emitted exitance of the light, RGB W/m^2.</Documentation>
      </DoubleVectorProperty>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
