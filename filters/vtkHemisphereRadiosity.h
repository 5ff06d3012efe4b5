/**
 * @class vtkHemisphereRadiosity
 * @brief Diffuse global illumination (radiosity) on a polygonal surface by
 * Monte Carlo ray shooting.
 *
 * Every polygon (or triangle strip) of the input is one patch with a uniform
 * radiosity, however it is triangulated. Materials come from cell arrays of 1
 * (grey) or 3 (RGB) components: `Reflectance` (diffuse reflectance, each
 * channel in [0, 1)) and `Emission` (emitted exitance, W/m^2 when the
 * coordinates are in metres); absent arrays give DefaultReflectance and no
 * emission. An optional integer `SurfaceId` array groups patches into
 * surfaces; without it, edge-connected patches with equal materials and
 * normals within 1 degree form one surface. Patches are one-sided unless TwoSided is on: a patch
 * emits, receives and reflects on the side its normal points to (right-hand rule of its point
 * order); light reaching a back face is absorbed.
 *
 * The solver is stochastic Jacobi shooting (see core/include/hemirad/solver.h):
 * the result converges to the exact radiosity of the mesh as Rays grows, with
 * an error falling like 1/sqrt(Rays). It is bitwise reproducible for a Seed
 * whatever NumberOfThreads.
 *
 * Output port 0: the input polygons and strips with the input's cell data and
 * these cell arrays (RGB = 3 components):
 * - `Radiosity` (RGB, W/m^2): B = E + rho H, the exitance of the patch
 * - `Irradiance` (RGB, W/m^2): H, the power received per unit area
 * - `Emission`, `Reflectance` (RGB): the materials used
 * - `SurfaceId` (int): the surface of each patch
 * - `RadiosityStdError` (RGB, W/m^2): standard error of Radiosity, from the
 *   spread of Batches independent solves
 * - `RadiosityError95` (RGB, W/m^2): half-width of a 95% interval of
 *   Radiosity (RadiosityStdError times Student's t for the batches)
 * - `RadiosityColor` (RGB unsigned char): Radiosity tone-mapped to sRGB for
 *   display with Map Scalars off (Exposure, WhitePoint, WhiteBalance)
 * - `TransportRays`: rays shot from the patch; `SubdivisionRays`: rays spent
 *   exploring its hemisphere; `VisualComplexity`: the strategy's estimate
 * and field data `TotalEmittedPower`, `AbsorbedPower`, `BackFacePower`,
 * `EscapedPower`, `UnshotPower` (RGB, W), `EnergyBalanceError` (relative),
 * `Iterations`, `TransportRays` (the rays that went into the result),
 * `SubdivisionRays`, `TracedRays` (every ray traced, batches a TargetError
 * solve set aside included), `EstimatedError` (the area-weighted relative
 * RMS standard error of Radiosity), `TargetReached`, `SolveSeconds`, `Strategy`,
 * `Seed`, `Converged`, `Partial`, `MemoryEstimate` (MiB),
 * `RadiosityColorWhitePoint` (W/m^2, the white point RadiosityColor used),
 * `ConvergenceHistory` (one tuple per iteration of every batch, in order:
 * batch, iteration (from 1), transport rays of the solve so far, seconds
 * since the solve started, the batch's unshot / emitted power after it; at
 * most 100000 per batch) and `BatchHistory` (one tuple per finished batch:
 * batch, rays so far, seconds, relative error of the mean so far:
 * sqrt(area-weighted mean SE^2) / area-weighted mean Radiosity, 0 (not yet
 * known) for the first).
 *
 * Output port 1 (`Hemispheres`): the leaf spherical triangles of the
 * hemispheres of the patches in GlyphPatchIds (or the GlyphCount patches with
 * the most leaves), on each patch's centroid, radius GlyphScale * sqrt(area);
 * cell data PatchId, Level, Density, Rays, SolidAngle, ProjectedSolidAngle,
 * VisibleSurfaceId. Empty for Uniform.
 *
 * Input: any vtkDataSet. Polydata is used as it is; other data (an
 * unstructured grid, an image, ...) by its outer surface, from
 * vtkDataSetSurfaceFilter, whose polygons carry the cell data of the cells
 * they bound: the output is that surface.
 *
 * Progress: UpdateProgress reports the fraction of Rays traced, with a text
 * naming the phase (building the scene, subdividing hemispheres, shooting
 * rays: batch and iteration). Cancel: SetAbortExecute(1) (from a progress
 * observer, or ParaView) is polled every 65536 rays; the filter then returns
 * what it has, a valid partial result with field data Partial = 1 (see
 * hemirad::SolverOptions::progress). The hemisphere subdivision itself is not
 * interrupted. The partial output stays the filter's output until a property
 * or the input changes.
 *
 * Caveats: vertex and line cells are dropped (with one warning counting
 * each kind); cells of zero area take no part in the transport (Radiosity =
 * Emission, Irradiance 0). Bad materials or non-finite points are errors
 * naming the cell and value. Settings outside their ranges are clamped, with
 * one warning listing each (requested, used, accepted range).
 *
 * Errors: a rejected input or solve is one vtkErrorMacro message, and the
 * request returns failure. The executive's "returned failure for request:
 * vtkInformation ..." dump that VTK adds after it is dropped (it is kept
 * after a failure that came with no message of the filter's own); the
 * executive's other errors are shown as usual (HemiRadFailureReport.h).
 */
#ifndef vtkHemisphereRadiosity_h
#define vtkHemisphereRadiosity_h

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "HemiRadFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class vtkDataSet;
class vtkExecutive;
class vtkPolyData;
class vtkTable;
namespace hemirad {
namespace adapter {
class FailureReport;
}
}  // namespace hemirad

/// A setter clamped to the range of the settings-table row `name`
/// (hemirad/settings.h) that also remembers a request outside it, so that
/// RequestData can say which settings it clamped (one warning listing them:
/// requested value, used value, accepted range). Get<name>MinValue() and
/// Get<name>MaxValue() give the table's range, as vtkSetClampMacro's would.
/// NaN is kept (and rejected with an error by the solve), not clamped.
#define hemiradSettingMacro(name, type)                                                 \
  virtual void Set##name(type _arg) {                                                   \
    const type used = this->ClampToTable(#name, _arg);                                  \
    if (this->name != used) {                                                           \
      this->name = used;                                                                \
      this->Modified();                                                                 \
    }                                                                                   \
  }                                                                                     \
  virtual type Get##name##MinValue() { return this->TableBound(#name, false, type{}); } \
  virtual type Get##name##MaxValue() { return this->TableBound(#name, true, type{}); }

class HEMIRADFILTERS_EXPORT vtkHemisphereRadiosity : public vtkPolyDataAlgorithm {
 public:
  static vtkHemisphereRadiosity* New();
  vtkTypeMacro(vtkHemisphereRadiosity, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// As vtkPolyDataAlgorithm's, and the executive's failure report after
  /// an error of the filter's own is dropped (see Errors above).
  void SetExecutive(vtkExecutive* executive) override;
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputVector,
                             vtkInformationVector* outputVector) override;
  ///@}

  // Strategy, Subdivision and Allocation take the values of the engine's
  // tables (hemirad::Strategy: the rows of hemirad/strategy.h; the choices
  // of the Subdivision and Allocation settings, hemirad/settings.h); the
  // filter restates none of them.

  ///@{
  /// How rays are spread over each patch's hemisphere. Uniform: plain
  /// cosine-weighted sampling (the default). LocalDensity: by the number of patches probe
  /// rays cross. GlobalDensity: by the number of patch centroids inside each
  /// spherical triangle's pyramid. VisibleSurface: subdivided where probe
  /// rays see different surfaces; VisibleSurfaceNeighbours: where a zone's
  /// surface differs from an edge neighbour's. Auto: a five-ray
  /// pilot per patch; patches that look mostly at the sky or at patches 16x
  /// apart in area are subdivided as by VisibleSurface with rays spread by
  /// importance, the others keep cosine sampling. *Dynamic: the allocation is steered
  /// by the distinct patches each region's rays reached in the previous
  /// iteration. Every strategy is unbiased; they differ in variance.
  vtkSetMacro(Strategy, int);
  vtkGetMacro(Strategy, int);
  ///@}

  ///@{
  /// Regular: subdivide every spherical triangle to MaxLevel and spread rays
  /// by the criterion's score. Adaptive: subdivide only where the criterion
  /// asks, then equal rays per leaf. (VisibleSurface is always adaptive.)
  hemiradSettingMacro(Subdivision, int);
  vtkGetMacro(Subdivision, int);
  ///@}

  ///@{
  /// How those shares meet the cosine. Projected (default): each leaf's
  /// share is multiplied by its mean cosine, so thin leaves along the horizon,
  /// which carry little power, get rays in proportion. PerLeaf: the paper's
  /// rule as written (equal rays per leaf, or by score, whatever the cosine).
  /// Both are unbiased; they differ in variance (bench/RESULTS.md).
  hemiradSettingMacro(Allocation, int);
  vtkGetMacro(Allocation, int);
  ///@}

  ///@{
  /// Deepest subdivision level (0: the four initial spherical triangles; a
  /// level multiplies the leaves by up to 4).
  hemiradSettingMacro(MaxLevel, int);
  vtkGetMacro(MaxLevel, int);
  ///@}

  ///@{
  /// Fraction of each patch's rays spread by projected solid angle (as plain
  /// cosine sampling would), the rest by visual complexity.
  hemiradSettingMacro(UniformFraction, double);
  vtkGetMacro(UniformFraction, double);
  ///@}

  ///@{
  /// LocalDensity, adaptive: split a spherical triangle whose mean density
  /// (patches crossed by its vertex probes) exceeds this.
  hemiradSettingMacro(DensityThreshold, double);
  vtkGetMacro(DensityThreshold, double);
  ///@}

  ///@{
  /// Where the rays' numbers come from (hemirad::PointSetKind, the rows of
  /// hemirad/points.h): PseudoRandom, or Sobol (Owen-scrambled Sobol'
  /// points, randomised quasi-Monte Carlo).
  hemiradSettingMacro(PointSet, int);
  vtkGetMacro(PointSet, int);
  ///@}

  ///@{
  /// How traced rays become received power (hemirad::EstimatorKind, the
  /// rows of hemirad/estimator.h).
  hemiradSettingMacro(Estimator, int);
  vtkGetMacro(Estimator, int);
  ///@}

  ///@{
  /// Half of each batch's first shot as next-event rays from the receivers
  /// to points on the emitters, weighted against the emitters' own rays
  /// (multiple importance sampling): less noise in the direct light.
  vtkSetMacro(DirectLight, bool);
  vtkGetMacro(DirectLight, bool);
  vtkBooleanMacro(DirectLight, bool);
  ///@}

  ///@{
  /// A control variate: gather a capped field of each patch's unshot
  /// radiosity instead of shooting it (unbiased, open scenes included).
  vtkSetMacro(ControlVariate, bool);
  vtkGetMacro(ControlVariate, bool);
  vtkBooleanMacro(ControlVariate, bool);
  ///@}

  ///@{
  /// Rays of the whole solve, in [1, 2^62]: transport rays and the
  /// strategy's hemisphere probes (at most half) come out of this budget.
  hemiradSettingMacro(Rays, vtkIdType);
  vtkGetMacro(Rays, vtkIdType);
  ///@}

  ///@{
  /// The area-weighted relative RMS error of Radiosity to reach, in [0, 1]
  /// (0: off): batches are added until EstimatedError is at most this, Rays
  /// then being a cap.
  hemiradSettingMacro(TargetError, double);
  vtkGetMacro(TargetError, double);
  ///@}

  ///@{
  /// Stop when the unshot power falls below this fraction of the emitted power.
  hemiradSettingMacro(ConvergenceThreshold, double);
  vtkGetMacro(ConvergenceThreshold, double);
  ///@}

  ///@{
  /// Upper bound on shooting iterations (per batch).
  hemiradSettingMacro(MaxIterations, int);
  vtkGetMacro(MaxIterations, int);
  ///@}

  ///@{
  /// Seed of the random streams, in [0, 2^63-1]; a seed gives bitwise-identical results.
  hemiradSettingMacro(Seed, vtkIdType);
  vtkGetMacro(Seed, vtkIdType);
  ///@}

  ///@{
  /// Independent solves the ray budget is split into, for RadiosityStdError.
  hemiradSettingMacro(Batches, int);
  vtkGetMacro(Batches, int);
  ///@}

  ///@{
  /// Worker threads; 0 uses every core. Does not change the result.
  hemiradSettingMacro(NumberOfThreads, int);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Treat every patch as a thin two-sided sheet (both faces emit and receive).
  vtkSetMacro(TwoSided, bool);
  vtkGetMacro(TwoSided, bool);
  vtkBooleanMacro(TwoSided, bool);
  ///@}

  ///@{
  /// Names of the input cell arrays holding the materials and surfaces.
  vtkSetStdStringFromCharMacro(ReflectanceArrayName);
  vtkGetCharFromStdStringMacro(ReflectanceArrayName);
  vtkSetStdStringFromCharMacro(EmissionArrayName);
  vtkGetCharFromStdStringMacro(EmissionArrayName);
  vtkSetStdStringFromCharMacro(SurfaceIdArrayName);
  vtkGetCharFromStdStringMacro(SurfaceIdArrayName);
  ///@}

  ///@{
  /// Grey-body mode: names of the input cell arrays of temperatures (K) and
  /// emissivities in (0, 1] (1 when absent). When the temperature array is
  /// present, Emission = Emissivity sigma T^4 and Reflectance = 1 -
  /// Emissivity, and the output has NetRadiativeFlux (W/m^2, positive
  /// leaving) and, in field data, the net power of each surface. An input
  /// with both a temperature array and an emission or reflectance array is
  /// an error.
  vtkSetStdStringFromCharMacro(TemperatureArrayName);
  vtkGetCharFromStdStringMacro(TemperatureArrayName);
  vtkSetStdStringFromCharMacro(EmissivityArrayName);
  vtkGetCharFromStdStringMacro(EmissivityArrayName);
  ///@}

  ///@{
  /// Reflectance of every patch when the input has no reflectance array.
  hemiradSettingMacro(DefaultReflectance, double);
  vtkGetMacro(DefaultReflectance, double);
  ///@}

  ///@{
  /// Input cell ids whose hemispheres are drawn on port 1; when empty, the
  /// GlyphCount patches with the most leaves are drawn.
  void SetGlyphPatchIds(const vtkIdType* ids, int n);
  void SetNumberOfGlyphPatchIds(int n);
  void SetGlyphPatchId(int i, vtkIdType id);
  int GetNumberOfGlyphPatchIds() const { return static_cast<int>(this->GlyphPatchIds.size()); }
  ///@}

  ///@{
  /// Number of hemispheres drawn when GlyphPatchIds is empty.
  hemiradSettingMacro(GlyphCount, int);
  vtkGetMacro(GlyphCount, int);
  ///@}

  ///@{
  /// Glyph radius as a multiple of the patch size (sqrt of its area).
  hemiradSettingMacro(GlyphScale, double);
  vtkGetMacro(GlyphScale, double);
  ///@}

  ///@{
  /// Memory the solve may use, in MiB (2^20 bytes). Before building the
  /// ray-tracing index the filter estimates, conservatively, what the solve
  /// needs (hemirad::estimateMemory) and refuses, with an error naming the
  /// estimate, the limit and what to change, when it would exceed this.
  /// 0 (default): automatic, 3/4 of this machine's physical memory (no check
  /// when that is unknown). The estimate is in the output's field data
  /// (MemoryEstimate, MiB). An allocation that fails anyway, in any step, is
  /// one error "out of memory while <step>: the estimate was ..." with the
  /// same advice (hemirad::outOfMemory).
  hemiradSettingMacro(MemoryLimit, vtkIdType);
  vtkGetMacro(MemoryLimit, vtkIdType);
  ///@}

  ///@{
  /// RadiosityColor (display-ready sRGB bytes, shown as they are with Map
  /// Scalars off): Radiosity times 2^Exposure / WhitePoint, clamped to
  /// [0, 1], sRGB-encoded. Exposure in stops (+1: twice as bright).
  /// WhitePoint in W/m^2: the radiosity (luminance) shown as white; 0
  /// (default): the 90th percentile of the non-emitting patches' luminance.
  /// WhiteBalance (default on): colours are divided by the emitters' mean
  /// colour first, so the light's own colour looks white (luminance kept).
  hemiradSettingMacro(Exposure, double);
  vtkGetMacro(Exposure, double);
  hemiradSettingMacro(WhitePoint, double);
  vtkGetMacro(WhitePoint, double);
  vtkSetMacro(WhiteBalance, bool);
  vtkGetMacro(WhiteBalance, bool);
  vtkBooleanMacro(WhiteBalance, bool);
  ///@}

  ///@{
  /// Smooth shading (default on): port 0 also gets point data Radiosity
  /// and RadiosityColor, the area-weighted mean of the cell values of the
  /// patches meeting at each point that belong to one surface (SurfaceId)
  /// and whose normals differ by at most CreaseAngle degrees (default 30)
  /// through shared edges. Points are duplicated only where such groups
  /// differ; the point array OriginalPointIds gives each point's input id;
  /// the cells, their order and their cell data are unchanged. Off: the
  /// input's points, no Radiosity point data (flat patches).
  vtkSetMacro(SmoothShading, bool);
  vtkGetMacro(SmoothShading, bool);
  vtkBooleanMacro(SmoothShading, bool);
  hemiradSettingMacro(CreaseAngle, double);
  vtkGetMacro(CreaseAngle, double);
  ///@}

  ///@{
  /// View factors (hemirad/view_factors.h): 0 Off, 1 WithRadiosity (after
  /// the solve), 2 Only (no radiosity solve: port 0 has the input's cells
  /// and the view-factor arrays alone). When computed, each patch traces
  /// ViewFactorRaysPerPatch rays (same strategy, point set, estimator,
  /// batches and seed as the solve) for its row of view factors; output
  /// port 2 is the table ViewFactors (columns i, j: input cell ids, F, and
  /// StdError), port 0 gets the cell arrays ViewFactorRowSum,
  /// ViewFactorRowSumStdError, SkyViewFactor and BackFaceViewFactor.
  /// ViewFactorClosure scales the factors so rows sum to 1 - sky - back
  /// (reciprocity kept). ViewFactorPatchIds: the input cells whose rows are
  /// computed (empty: every cell).
  hemiradSettingMacro(ViewFactors, int);
  vtkGetMacro(ViewFactors, int);
  hemiradSettingMacro(ViewFactorRaysPerPatch, vtkIdType);
  vtkGetMacro(ViewFactorRaysPerPatch, vtkIdType);
  vtkSetMacro(ViewFactorClosure, bool);
  vtkGetMacro(ViewFactorClosure, bool);
  vtkBooleanMacro(ViewFactorClosure, bool);
  void SetNumberOfViewFactorPatchIds(int n);
  void SetViewFactorPatchId(int i, vtkIdType id);
  int GetNumberOfViewFactorPatchIds() const {
    return static_cast<int>(this->ViewFactorPatchIds.size());
  }
  ///@}

  /// The engine's settings and strategy tables as JSON
  /// (hemirad::settingsTableJson): every property's name, keyword, kind,
  /// default, range, choices, group and doc. The Python API and the command
  /// line are made from it.
  static const char* GetSettingsTable();

  /// The table's message for a whole number outside the range of setting
  /// `name` (an Integer setting or an id list's id), exact up to 2^63-1:
  /// "Rays is 0; it must be a whole number in [1, 2^62]"; empty within the
  /// range or when no such setting has that name. The plugin's id widgets
  /// (plugin/pqHemiRadIdsWidget) mark what they hold with it.
  static std::string GetSettingRangeError(const char* name, vtkIdType value);

  /// Bytes the memory estimate counts per hemisphere leaf
  /// (hemirad::kBytesPerLeaf, from the engine's types).
  static double GetBytesPerLeaf();
  /// Bytes the memory estimate counts per patch of a subdividing strategy
  /// (hemirad::kHemisphereBytesPerPatch, from the engine's types).
  static double GetHemisphereBytesPerPatch();

  /// The memory limit in MiB that applies (MemoryLimit, or the automatic
  /// one); 0 when none does.
  vtkIdType GetEffectiveMemoryLimit() const;

  vtkHemisphereRadiosity(const vtkHemisphereRadiosity&) = delete;
  void operator=(const vtkHemisphereRadiosity&) = delete;

 protected:
  vtkHemisphereRadiosity();
  ~vtkHemisphereRadiosity() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Any vtkDataSet: polydata is used as it is, other data by its surface
  /// (vtkDataSetSurfaceFilter).
  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// Ports 0 and 1 vtkPolyData, port 2 the ViewFactors vtkTable.
  int FillOutputPortInformation(int port, vtkInformation* info) override;

 private:
  struct Property;  ///< a settings-table row bound to its member (vtkHemisphereRadiosity.cxx)
  struct Run;       ///< the state of one RequestData (vtkHemisphereRadiosity.cxx)

  // The steps of RequestData, in order; each returns false after an error.
  /// The input's surface (the input itself when it is polydata) into run.
  void TakeSurface(vtkDataSet* given, Run& run);
  /// Properties -> the engine's options and sampler.
  bool MakeSettings(Run& run);
  /// This process's piece, every process's patches, the memory check, the Scene.
  bool GatherScene(Run& run);
  bool GatherPieces(Run& run);
  bool CheckMemory(Run& run);
  bool BuildScene(Run& run);
  /// Collective, after the gathered scene failed with `error` on every
  /// process: the first process whose own piece fails, and why (else `error`).
  static std::string PieceError(const Run& run, const std::string& error);
  /// "out of memory while <step>: ..." (hemirad::outOfMemory) for run's
  /// estimate and limit.
  static std::string OutOfMemory(const Run& run, const char* step);
  void WarnAboutCells(const Run& run);
  bool Solve(Run& run);
  /// The view factors, when asked for (after the solve).
  bool ComputeViewFactors(Run& run);
  /// The solve's and the view factors' warnings (process 0).
  void WarnAboutResults(const Run& run);
  /// Port 0's cell and field arrays, port 1's glyphs.
  void WriteOutputs(const Run& run, vtkPolyData* output, vtkPolyData* glyphs, vtkTable* factors);

  /// The input and every setting that shapes the solve
  /// (hemirad::settingShapesTheSolve), as one string.
  std::string SolveKey(vtkDataSet* given) const;
  /// Collective: moves the last finished solve into run when its key is
  /// `key` on every process, and returns true; otherwise frees it (before a
  /// new solve allocates) and returns false.
  bool TakeLastSolve(const std::string& key, Run& run);

  /// The value clamped to the table's range of setting `name`; a clamped
  /// request is recorded for the report (see hemiradSettingMacro).
  int ClampToTable(const char* name, int value);
  vtkIdType ClampToTable(const char* name, vtkIdType value);
  double ClampToTable(const char* name, double value);
  /// The table's minimum (max false) or maximum of setting `name`, as the type of the last
  /// argument.
  int TableBound(const char* name, bool max, int) const;
  vtkIdType TableBound(const char* name, bool max, vtkIdType) const;
  double TableBound(const char* name, bool max, double) const;
  /// Records (or forgets, when not clamped) a request outside a setting's range.
  void NoteClamp(const char* name, bool clamped, double requested, double used, double min,
                 double max);
  /// One line listing every clamped setting, empty when none is.
  std::string ClampReport() const;
  /// Whether the user or ParaView asked to stop (AbortExecute, of this
  /// filter or its container), without CheckAbort's AbortOutput, which would
  /// make the executive discard the partial result.
  bool AbortRequested();
  /// A step's error (nothing when empty): an allocation failure as it is
  /// (OutOfMemory), anything else as invalid input.
  void ReportError(const std::string& error);

  /// Drops the executive's dump after this filter's errors (hemiradErrorMacro).
  std::unique_ptr<hemirad::adapter::FailureReport> Failures;

  /// The last finished (not interrupted) solve and its SolveKey: a change of
  /// Color or Glyphs settings alone redraws from it instead of solving again.
  /// It holds the solve's memory (the Scene, the sampler, the results) until
  /// the next update that needs a new solve, or the filter's deletion.
  std::unique_ptr<Run> LastSolve;
  std::string LastSolveKey;

  struct Clamp {
    double requested, used, min, max;
  };
  std::map<std::string, Clamp> Clamped;

  // The properties: one per row of the settings table, in its order; the
  // constructor sets each to the table's default.
  int Strategy;
  int Subdivision;
  int Allocation;
  int MaxLevel;
  double UniformFraction;
  double DensityThreshold;
  int PointSet;
  int Estimator;
  bool DirectLight;
  bool ControlVariate;
  vtkIdType Rays;
  double TargetError;
  double ConvergenceThreshold;
  int MaxIterations;
  vtkIdType Seed;
  int Batches;
  int NumberOfThreads;
  bool TwoSided;
  std::string ReflectanceArrayName;
  std::string EmissionArrayName;
  std::string TemperatureArrayName;
  std::string EmissivityArrayName;
  std::string SurfaceIdArrayName;
  double DefaultReflectance;
  std::vector<vtkIdType> GlyphPatchIds;
  int GlyphCount;
  double GlyphScale;
  vtkIdType MemoryLimit;
  double Exposure;
  double WhitePoint;
  bool WhiteBalance;
  bool SmoothShading;
  double CreaseAngle;
  int ViewFactors;
  vtkIdType ViewFactorRaysPerPatch;
  bool ViewFactorClosure;
  std::vector<vtkIdType> ViewFactorPatchIds;
};

#endif
