// unstructured_field.h -- a 3-D field on an unstructured mesh (FVCOM: (time, siglay, node |
// nele) with nv(three, nele); SCHISM / UGRID: (time, node, level) with the mesh and the
// per-node z levels in sibling files), resampled once per time step onto a regular grid of
// columns in the lake-local frame, so the structured pipeline renders it unchanged.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geometry/shoreline.h"
#include "render/volume_grid.h"
#include "src/io/netcdf_file.h"

namespace lakecast {

struct DatasetOptions;

/// How the mesh was understood, for FieldLayout / `info`.
struct UnstructuredLayout {
    std::string timeDim, layerDim, pointDim;  // pointDim: node or element dimension
    std::string depthVariable;
    std::string horizontalDescription, verticalDescription;
    std::string crsName, fileCrsName, crsSource;
    bool geographic = false;
    std::vector<std::string> notes;     // facts for `info`
    std::vector<std::string> warnings;  // approximations
};

class UnstructuredField {
  public:
    /// True when the file holds an FVCOM mesh (nv), a UGRID mesh_topology, or is one of
    /// SCHISM's per-variable files (nSCHISM_hgrid_node): this reader handles or explains it.
    static bool detect(const NcFile &file);
    /// Sets up the mesh, the grid (its columns, depth and levels in `grid`) and the field.
    /// Throws lakecast::Error naming what is missing or not supported.
    static std::unique_ptr<UnstructuredField> open(const NcFile &file,
                                                   const DatasetOptions &options,
                                                   GridGeometry &grid, UnstructuredLayout &layout);
    ~UnstructuredField();

    const NcVar &field() const;
    /// The time dimension's length (1 without one).
    int timeCount() const;
    /// One time step on the grid, voxelIndex() order, NaN blank (outside the mesh, land).
    void readStep(int t, std::vector<float> &out) const;
    /// The mesh's boundary rings in the lake-local frame (outer rings and islands).
    const Shoreline &shoreline() const;

    struct Impl;

  private:
    explicit UnstructuredField(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

}  // namespace lakecast
