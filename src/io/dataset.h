// dataset.h -- reading CF NetCDF model output one time step at a time (netCDF-C inside).
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "geometry/shoreline.h"
#include "render/volume_grid.h"

namespace lakecast {

struct DatasetOptions {
    std::string variable;       // name or standard_name; empty = pick the first 3D/4D field
    std::string maskVariable;   // optional (e.g. mask_rho); empty = auto-detect
    std::string depthVariable;  // optional bathymetry variable (e.g. h); empty = auto-detect
    /// > 0: the depth (metres) of every water column when the file has no bathymetry
    /// variable (a flat bed, stated in the warnings). 0 = the nominal depth (nominalDepth),
    /// which requireWaterDepth() refuses for sigma layers.
    double assumeDepth = 0.0;
};

/// Everything `lakecast info` reports about one variable of the file.
struct VariableSummary {
    std::string name, standardName, longName, units, type;
    std::vector<std::string> dims;
    std::vector<std::size_t> shape;
    bool packed = false;  // scale_factor / add_offset present
    // Filled by Dataset::variables(true): unpacked range over the valid values
    // (fill, missing_value and valid_min/max/range applied; the mask is not).
    bool hasRange = false;
    double minValue = 0.0, maxValue = 0.0;
    std::size_t validCount = 0, totalCount = 0;
    std::string note;  // e.g. "_FillValue (float) ignored: cannot apply to a short variable"
};

struct DimensionSummary {
    std::string name;
    std::size_t length = 0;
    bool unlimited = false;
};

struct AttributeSummary {
    std::string name, value;  // value as text (numbers joined by ", ")
};

/// How the chosen field's dimensions and coordinates were understood.
struct FieldLayout {
    std::string timeDim, layerDim, yDim, xDim;  // file dimension names ("" = absent)
    std::string maskVariable, depthVariable;    // "" = none found
    std::string verticalDescription;            // e.g. "ocean_sigma_coordinate 'sigma'"
    std::string horizontalDescription;          // e.g. "projected x/y (m)"
    std::string timeUnits, calendar;
    std::string crsName;       // the lake-local frame's CRS, short name; "" = unknown
    std::string fileCrsName;   // the CRS of the file's coordinates; "" = unknown
    std::string crsSource;     // where fileCrsName came from, e.g. "grid_mapping 'crs': crs_wkt"
    bool curvilinear = false;  // 2D lon/lat approximated by a regular grid (see notes)
    bool geographic = false;   // lon/lat degrees converted to metres (local equirectangular)
    bool flippedY = false, flippedX = false, flippedK = false;
    /// No bathymetry variable and no DatasetOptions::assumeDepth: every water column got
    /// the nominal depth (1 m for sigma layers, the deepest z level's bottom for z levels).
    bool depthNominal = false;
    std::vector<std::string> notes;     // everything `info` lists under "notes"
    std::vector<std::string> warnings;  // the notes that are approximations / assumptions
};

/// The file-level contents, for files without a renderable field (see Dataset::summarizeFile).
struct FileSummary {
    std::string path;
    std::vector<DimensionSummary> dimensions;
    std::vector<AttributeSummary> globalAttributes;
    std::vector<VariableSummary> variables;
    std::string unsupportedGrid;  // e.g. "an unstructured (triangular, FVCOM) mesh: ..."
};

/// An open CF NetCDF file and one chosen scalar field on a (time, layer, y, x) grid.
/// Not thread-safe: netCDF-C is not, so call readStep() from one thread at a time.
/// Blank (NaN) voxels: fill, missing_value, outside valid_min/max/range, mask = 0, land
/// (no valid depth) and, for z-levels, layer centres below the bed.
///
/// Streaming (movies, long series): open() reads only the header, the coordinates, the
/// mask and the depth -- never the field. readStep(t) reads exactly one time step (one
/// hyperslab) and keeps nothing: resident memory is what the caller holds, stepBytes()
/// per step (plus a transient raw buffer of the same size during the call). A caller that
/// keeps at most two steps (e.g. for interpolation) uses readStep(t, buffer) to reuse two
/// buffers. One Dataset per variable: open another for a second field on the same file.
class Dataset {
  public:
    /// Opens and validates; throws lakecast::Error (missing / truncated file, not NetCDF,
    /// missing variable -- the message lists the available ones --, wrong rank, a grid
    /// that does not fit in memory, non-monotonic coordinates, empty lake, ...).
    static Dataset open(const std::string &path, const DatasetOptions &options = {});
    ~Dataset();
    Dataset(Dataset &&) noexcept;
    Dataset &operator=(Dataset &&) noexcept;

    const std::string &path() const;
    const VariableSummary &variable() const;
    const GridGeometry &grid() const;
    int timeCount() const;
    double timeSeconds(int t) const;     // seconds since 1970-01-01T00:00:00Z
    std::string timeLabel(int t) const;  // ISO 8601
    /// Step t's time coordinate as stored (unpacked, file units); t itself without one.
    double timeValue(int t) const;
    /// The label of any time coordinate value in the file's calendar (ISO 8601; "step 2.5"
    /// without a time coordinate): an interpolated movie frame's time stamp.
    std::string timeLabelAt(double value) const;
    /// Time step t as grid().voxelCount() floats in voxelIndex() order, NaN blank.
    std::vector<float> readStep(int t) const;
    /// The same into out (resized; its capacity is reused from step to step).
    void readStep(int t, std::vector<float> &out) const;
    /// Bytes of one step as readStep returns it (voxelCount() floats).
    std::size_t stepBytes() const;
    VolumeGrid readVolume(int t) const;
    /// The approximations and assumptions made reading the file ("no x/y or lon/lat
    /// coordinates found: unit spacing (1 m) assumed", ...): commands print them as
    /// warnings (printDatasetWarnings); `info` lists every note of layout().
    const std::vector<std::string> &warnings() const;
    /// For a field on an unstructured mesh (FVCOM, UGRID, SCHISM): the mesh's boundary
    /// (outer rings and islands) in the grid's lake-local frame, the lake shell's default
    /// shoreline; nullptr for structured grids.
    const Shoreline *meshShoreline() const;

    // -- what `lakecast info` reports --
    const FieldLayout &layout() const;
    const std::vector<DimensionSummary> &dimensions() const;
    const std::vector<AttributeSummary> &globalAttributes() const;
    /// All variables of the file; withRanges reads each (slab by slab) for its value range.
    std::vector<VariableSummary> variables(bool withRanges) const;
    /// Names of the data variables (not coordinates), as listed in error messages.
    std::vector<std::string> dataVariableNames() const;
    /// Dimensions, global attributes and variables of any NetCDF file (no field needed).
    /// Throws lakecast::Error for a missing or non-NetCDF file.
    static FileSummary summarizeFile(const std::string &path, bool withRanges);

  private:
    Dataset();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Prints data.warnings() to err as "lakecast: warning: FILE: ..." lines, each once per
/// process (commands that open the same file several times warn once).
void printDatasetWarnings(const Dataset &data, std::ostream &err);

/// For the commands that build the lake's geometry (shell, render, movie, bench, demo):
/// throws lakecast::Error when the field is on sigma layers and the file gave no water depth
/// (FieldLayout::depthNominal): the layers are fractions of a depth that is unknown, so a
/// nominal 1 m lake would be drawn and certified. The message names the file, the depth
/// names looked for and the two ways out (a depth variable, an assumed depth). `depthOption`
/// and `assumeOption` are the names of those options in the calling command.
void requireWaterDepth(const Dataset &data, const std::string &depthOption,
                       const std::string &assumeOption);

}  // namespace lakecast
