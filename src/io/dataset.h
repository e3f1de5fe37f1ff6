// dataset.h -- reading CF NetCDF model output one time step at a time (netCDF-C inside).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/volume_grid.h"

namespace lakecast {

struct DatasetOptions {
    std::string variable;      // name or standard_name; empty = pick the first 3D/4D field
    std::string maskVariable;  // optional (e.g. mask_rho); empty = auto-detect
    std::string depthVariable; // optional bathymetry variable (e.g. h); empty = auto-detect
};

/// Everything `lakecast info` reports about one variable of the file.
struct VariableSummary {
    std::string name, standardName, longName, units, type;
    std::vector<std::string> dims;
    std::vector<std::size_t> shape;
    bool packed = false;  // scale_factor / add_offset present
};

/// An open CF NetCDF file and one chosen scalar field on a (time, layer, y, x) grid.
/// Memory is bounded by one time step: readStep() reads only that step.
class Dataset {
  public:
    /// Opens and validates; throws lakecast::Error (missing file, not NetCDF, missing
    /// variable -- the message lists the available ones --, wrong rank, ...).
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
    /// Time step t as grid().voxelCount() floats in voxelIndex() order, NaN blank.
    std::vector<float> readStep(int t) const;
    VolumeGrid readVolume(int t) const;

  private:
    Dataset();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace lakecast
