// dataset.cpp -- the Dataset facade: choose the field, put its grid together from the
// pure set-up functions (cf_roles, horizontal_grid, water_columns, vertical_coord,
// time_coord) and read one time step at a time (netcdf_file).
#include "src/io/dataset.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>

#include "geometry/error.h"
#include "src/io/cf_roles.h"
#include "src/io/grid_columns.h"
#include "src/io/horizontal_grid.h"
#include "src/io/netcdf_file.h"
#include "src/io/time_coord.h"
#include "src/io/unstructured_field.h"
#include "src/io/vertical_coord.h"
#include "src/io/water_columns.h"

namespace lakecast {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// Bytes of memory the system can still give (MemAvailable, else free pages).
double availableMemory() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kb = 0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024.0;
    const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? double(pages) * double(size)
                                 : std::numeric_limits<double>::infinity();
}

std::string gib(double bytes) {
    char b[64];
    std::snprintf(b, sizeof b, "%.1f GiB", bytes / (1024.0 * 1024.0 * 1024.0));
    return b;
}

VariableSummary summarize(const NcFile &f, const NcVar &v) {
    VariableSummary s;
    s.name = v.name;
    s.standardName = f.attText(v, "standard_name");
    s.longName = f.attText(v, "long_name");
    s.units = f.attText(v, "units");
    s.type = ncTypeName(v.type);
    s.dims = v.dims;
    s.shape = v.shape;
    if (ncIsNumeric(v.type)) {
        const Packing p = f.packing(v);
        s.packed = p.packed;
        s.note = p.note;
    }
    return s;
}

/// Value range over the valid values, read in pieces of bounded size.
void computeRange(const NcFile &f, const NcVar &v, VariableSummary &s) {
    if (!ncIsNumeric(v.type)) return;
    const std::size_t total = v.valueCount();
    s.totalCount = total;
    if (total == 0) return;
    const Packing p = f.packing(v);
    // Read in pieces of at most kPiece values: leading dims one index at a time, the next
    // one in blocks (a huge variable never needs more than one piece of memory).
    // 128 k values (1 MB as doubles, one step of a demo-sized field): the buffer stays in
    // the cache, and a piece is usually one or a few whole chunks.
    constexpr std::size_t kPiece = std::size_t(1) << 17;
    const std::size_t rank = v.shape.size();
    std::vector<std::size_t> start(rank, 0), count = v.shape;
    std::size_t lead = 0, per = total;
    while (lead + 1 < rank && per > kPiece) {
        per /= v.shape[lead];
        count[lead] = 1;
        ++lead;
    }
    const std::size_t inner = rank ? per / v.shape[lead] : 1;
    const std::size_t block =
        rank ? std::max<std::size_t>(
                   1, std::min(v.shape[lead], kPiece / std::max<std::size_t>(inner, 1)))
             : 1;
    // Not zero-filled: readRaw writes every value of a piece before it is read.
    const std::unique_ptr<double[]> raw(new double[block * inner]);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t valid = 0;
    for (std::size_t done = 0; done < total;) {
        std::size_t n = inner;
        if (rank) {
            count[lead] = std::min(block, v.shape[lead] - start[lead]);
            n = count[lead] * inner;
        }
        f.readRaw(v, start, count, raw.get());
        for (std::size_t q = 0; q < n; ++q) {
            const double x = p.unpackDouble(raw[q]);
            if (std::isnan(x)) continue;
            ++valid;
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        done += n;
        if (!rank) break;
        // Next piece: advance dim `lead` by the block, then the leading dims (odometer).
        start[lead] += count[lead];
        for (std::size_t d = lead; d > 0 && start[d] >= v.shape[d]; --d) {
            start[d] = 0;
            ++start[d - 1];
        }
    }
    s.validCount = valid;
    if (valid) {
        s.hasRange = true;
        s.minValue = lo;
        s.maxValue = hi;
    }
}

}  // namespace

struct Dataset::Impl {
    std::unique_ptr<NcFile> file;
    FieldChoice choice;
    VariableSummary summary;
    Packing pack;
    GridGeometry grid;
    FieldLayout layout;
    std::vector<DimensionSummary> dims;
    std::vector<AttributeSummary> globals;
    int nt = 1;
    TimeCoord time;
    std::vector<unsigned char> water;  // per column, grid order
    bool blankBelowBed = false;
    SCoordinate scoord;           // ROMS: each column resampled per step (vtransform != 0)
    const NcVar *zeta = nullptr;  // its free surface on the field's columns, if any
    SlabIndex stepIndex;          // grid (i, j, k) -> offset in one step's slab
    std::vector<std::size_t> start, count;   // one step's hyperslab (start[time] = t)
    std::size_t timeAxis = std::size_t(-1);  // index of the time dim in the field's dims
    std::size_t slabValues = 0;
    std::unique_ptr<UnstructuredField> mesh;  // a field on an unstructured mesh, resampled

    const NcVar &field() const { return *choice.field; }
    void warn(const std::vector<std::string> &w) {
        layout.notes.insert(layout.notes.end(), w.begin(), w.end());
        layout.warnings.insert(layout.warnings.end(), w.begin(), w.end());
    }
    void inform(const std::vector<std::string> &w) {
        layout.notes.insert(layout.notes.end(), w.begin(), w.end());
    }
    void checkSizes() const;
    void setUpStepIndex();
    void openUnstructured(const DatasetOptions &options);
};

void Dataset::Impl::checkSizes() const {
    const NcVar &v = field();
    const char *names[] = {"", "time", "layer", "y", "x"};
    for (Role r : {Role::Layer, Role::Y, Role::X})
        if (choice.lenOf(r) == 0)
            throw Error(file->where(v.name) + ": expected at least one " + names[int(r)] +
                        " index, found dimension '" + choice.dimOf(r) + "' of length 0");
    if (!choice.dimOf(Role::Time).empty() && choice.lenOf(Role::Time) == 0)
        throw Error(file->where(v.name) +
                    ": expected at least one time step, found no records "
                    "in the time dimension '" +
                    choice.dimOf(Role::Time) + "'");
    // Fail before allocating: one step (output floats + the raw slab) and the columns.
    const double columns = double(choice.lenOf(Role::Y)) * double(choice.lenOf(Role::X));
    const double voxels = columns * double(choice.lenOf(Role::Layer));
    const double rawBytes = ncFitsFloat(v.type) ? 4.0 : 8.0;
    const double need = voxels * (4.0 + rawBytes) + columns * 24.0;
    const double avail = availableMemory();
    if (need > avail)
        throw Error(file->where(v.name) + ": " + std::to_string(choice.lenOf(Role::X)) + " x " +
                    std::to_string(choice.lenOf(Role::Y)) + " x " +
                    std::to_string(choice.lenOf(Role::Layer)) + " cells need about " + gib(need) +
                    " of memory for one time step, but only " + gib(avail) +
                    " is available (expected a grid that fits in memory)");
}

void Dataset::Impl::setUpStepIndex() {
    const NcVar &v = field();
    const std::size_t rank = v.shape.size();
    start.assign(rank, 0);
    count = v.shape;
    stepIndex = SlabIndex{};
    stepIndex.nx = grid.nx;
    stepIndex.ny = grid.ny;
    stepIndex.nk = grid.nk;
    stepIndex.flipX = layout.flippedX;
    stepIndex.flipY = layout.flippedY;
    stepIndex.flipK = layout.flippedK;
    std::size_t stride = 1;
    for (std::size_t d = rank; d-- > 0;) {
        switch (choice.roles[d]) {
            case Role::Time:
                timeAxis = d;
                count[d] = 1;
                break;
            case Role::Layer:
                stepIndex.sk = stride;
                break;
            case Role::Y:
                stepIndex.sy = stride;
                break;
            case Role::X:
                stepIndex.sx = stride;
                break;
            case Role::None:
                count[d] = 1;
                break;
        }
        stride *= count[d];
    }
    slabValues = stride;
}

/// A field on an unstructured mesh: resampled onto a regular grid (unstructured_field.h).
void Dataset::Impl::openUnstructured(const DatasetOptions &options) {
    Impl &m = *this;
    const NcFile &f = *m.file;
    UnstructuredLayout u;
    m.mesh = UnstructuredField::open(f, options, m.grid, u);
    const NcVar &v = m.mesh->field();
    m.choice.field = &v;
    m.summary = summarize(f, v);
    m.pack = f.packing(v);
    FieldLayout &l = m.layout;
    if (!m.pack.note.empty()) m.warn({"'" + v.name + "': " + m.pack.note});
    l.timeDim = u.timeDim;
    l.layerDim = u.layerDim;
    l.xDim = u.pointDim;
    l.yDim = "(mesh)";
    l.depthVariable = u.depthVariable;
    l.horizontalDescription = u.horizontalDescription;
    l.verticalDescription = u.verticalDescription;
    l.crsName = u.crsName;
    l.fileCrsName = u.fileCrsName;
    l.crsSource = u.crsSource;
    l.geographic = u.geographic;
    m.inform(u.notes);
    m.warn(u.warnings);
    m.water.assign(m.grid.columnCount(), 0);
    for (std::size_t c = 0; c < m.water.size(); ++c) m.water[c] = std::isfinite(m.grid.depth[c]);
    m.nt = m.mesh->timeCount();
    m.time = timeCoord(f, l.timeDim, m.nt);
    l.timeUnits = m.time.units;
    l.calendar = m.time.calendar;
    m.warn(m.time.notes);
    f.limitChunkCache(v);
}

// ---- Dataset --------------------------------------------------------------------------

Dataset::Dataset() : m_impl(std::make_unique<Impl>()) {}
Dataset::~Dataset() = default;
Dataset::Dataset(Dataset &&) noexcept = default;
Dataset &Dataset::operator=(Dataset &&) noexcept = default;

Dataset Dataset::open(const std::string &path, const DatasetOptions &options) {
    Dataset ds;
    Impl &m = *ds.m_impl;
    m.file = std::make_unique<NcFile>(path);
    const NcFile &f = *m.file;
    for (const NcDim &d : f.dimensions()) m.dims.push_back({d.name, d.length, d.unlimited});
    for (const NcAttribute &a : f.globalAttributes()) m.globals.push_back({a.name, a.value});
    if (UnstructuredField::detect(f)) {
        m.openUnstructured(options);
        return ds;
    }
    m.choice = chooseField(f, options.variable);
    const NcVar &v = m.field();
    m.summary = summarize(f, v);
    m.pack = f.packing(v);
    FieldLayout &l = m.layout;
    if (!m.pack.note.empty()) m.warn({"'" + v.name + "': " + m.pack.note});
    l.timeDim = m.choice.dimOf(Role::Time);
    l.layerDim = m.choice.dimOf(Role::Layer);
    l.yDim = m.choice.dimOf(Role::Y);
    l.xDim = m.choice.dimOf(Role::X);
    for (std::size_t d = 0; d < m.choice.roles.size(); ++d)
        if (m.choice.roles[d] == Role::None && v.shape[d] == 1)
            m.inform({"singleton dimension '" + v.dims[d] + "' ignored"});
    m.checkSizes();

    // Horizontal
    GridGeometry &g = m.grid;
    HorizontalGrid h = horizontalGrid(f, v, l.yDim, l.xDim, int(m.choice.lenOf(Role::Y)),
                                      int(m.choice.lenOf(Role::X)));
    g.nx = h.nx;
    g.ny = h.ny;
    g.dx = h.dx;
    g.dy = h.dy;
    g.x0 = h.x0;
    g.y0 = h.y0;
    g.originX = h.originX;
    g.originY = h.originY;
    g.crsWkt = h.crsWkt;
    l.crsName = h.crsName;
    l.fileCrsName = h.fileCrsName;
    l.crsSource = h.crsSource;
    l.horizontalDescription = h.description;
    l.curvilinear = h.curvilinear;
    l.geographic = h.geographic;
    l.flippedX = h.flipX;
    l.flippedY = h.flipY;
    m.warn(h.notes);

    // Vertical: the coordinate's formula_terms may name the bathymetry.
    g.nk = int(m.choice.lenOf(Role::Layer));
    const VerticalTerms terms = verticalTerms(f, l.layerDim);
    const ColumnFrame frame{&f, l.yDim, l.xDim, g.nx, g.ny, l.flippedX, l.flippedY};
    WaterColumns w =
        waterColumns(frame, options.maskVariable, options.depthVariable, terms.formulaDepth());
    l.maskVariable = w.maskVariable;
    l.depthVariable = w.depthVariable;
    m.inform(w.info);
    m.warn(w.notes);
    m.water = std::move(w.water);
    g.depth = std::move(w.depth);
    VerticalCoord vc;
    if (l.layerDim.empty()) {
        // A 2-D field (time?, y, x): a map, one layer standing for the whole water column
        vc.kind = VerticalKind::Sigma;
        vc.levels = {0.5f};
        vc.description = "none: a 2-D field (a map; one layer stands for the water column)";
    } else {
        vc = verticalCoord(f, terms, g.nk, medianDepth(g.depth));
    }
    g.vertical = vc.kind;
    g.levels = vc.levels;
    l.flippedK = vc.flipK;
    l.verticalDescription = vc.description;
    m.blankBelowBed = vc.blankBelowBed;
    m.scoord = vc.scoord;
    if (m.scoord.vtransform != 0 && !m.scoord.zetaVariable.empty()) {
        const NcVar *z = f.find(m.scoord.zetaVariable);
        // (time, y, x) or (y, x): on the field's columns, one value per step or fixed.
        int onCols = 0;
        bool fits = true;
        for (std::size_t d = 0; d < z->dims.size(); ++d) {
            if (z->dims[d] == l.yDim || z->dims[d] == l.xDim)
                ++onCols;
            else if (z->dims[d] != l.timeDim && z->shape[d] != 1)
                fits = false;
        }
        if (fits && onCols == 2)
            m.zeta = z;
        else
            m.warn({"free surface '" + z->name + "' " + joinDims(z->dims) +
                    " is not on the field's columns: zeta taken as 0"});
    }
    m.inform(vc.info);
    m.warn(vc.notes);
    if (l.depthVariable.empty()) {
        // No bathymetry: every water column gets the assumed depth, else a nominal one
        // (which the geometry commands refuse for sigma layers: requireWaterDepth).
        const bool assumed = options.assumeDepth > 0.0;
        const float depth = assumed ? float(options.assumeDepth) : nominalDepth(vc);
        for (std::size_t c = 0; c < g.depth.size(); ++c) g.depth[c] = m.water[c] ? depth : kNaN;
        l.depthNominal = !assumed;
        m.warn({"no bathymetry variable found: every water column is " + fmtNum(depth) +
                " m deep (" + (assumed ? "assumed: a flat bed, not the lake's" : "nominal") + ")"});
    } else if (options.assumeDepth > 0.0) {
        m.warn({"the assumed depth of " + fmtNum(options.assumeDepth) +
                " m is not used: the file's bathymetry variable '" + l.depthVariable +
                "' gives the depth"});
    }

    // Time
    m.nt = int(m.choice.lenOf(Role::Time));
    m.time = timeCoord(f, l.timeDim, m.nt);
    l.timeUnits = m.time.units;
    l.calendar = m.time.calendar;
    m.warn(m.time.notes);

    m.setUpStepIndex();
    f.limitChunkCache(v);  // steps are streamed: memory must not grow with the series
    return ds;
}

const std::string &Dataset::path() const { return m_impl->file->path(); }
const VariableSummary &Dataset::variable() const { return m_impl->summary; }
const GridGeometry &Dataset::grid() const { return m_impl->grid; }
int Dataset::timeCount() const { return m_impl->nt; }
const FieldLayout &Dataset::layout() const { return m_impl->layout; }
const std::vector<std::string> &Dataset::warnings() const { return m_impl->layout.warnings; }
const Shoreline *Dataset::meshShoreline() const {
    if (!m_impl->mesh || m_impl->mesh->shoreline().polygons.empty()) return nullptr;
    return &m_impl->mesh->shoreline();
}
const std::vector<DimensionSummary> &Dataset::dimensions() const { return m_impl->dims; }
const std::vector<AttributeSummary> &Dataset::globalAttributes() const { return m_impl->globals; }

double Dataset::timeSeconds(int t) const {
    if (t < 0 || t >= m_impl->nt)
        throw Error(m_impl->file->where(m_impl->field().name) + ": time step " + std::to_string(t) +
                    " out of range (0.." + std::to_string(m_impl->nt - 1) + ")");
    return m_impl->time.seconds[t];
}

std::string Dataset::timeLabel(int t) const {
    timeSeconds(t);
    return m_impl->time.labels[t];
}

double Dataset::timeValue(int t) const {
    timeSeconds(t);  // range check
    return m_impl->time.values[t];
}

std::string Dataset::timeLabelAt(double value) const {
    if (m_impl->time.axis) return m_impl->time.axis->isoLabel(value);
    std::ostringstream os;
    os << "step " << value;
    return os.str();
}

std::size_t Dataset::stepBytes() const { return m_impl->grid.voxelCount() * sizeof(float); }

void Dataset::readStep(int t, std::vector<float> &out) const {
    const Impl &m = *m_impl;
    timeSeconds(t);  // range check
    std::vector<std::size_t> start = m.start;
    if (m.timeAxis != std::size_t(-1)) start[m.timeAxis] = std::size_t(t);
    const std::string what =
        "reading variable '" + m.field().name + "' at time step " + std::to_string(t);
    if (m.mesh) {
        m.mesh->readStep(t, out);
        return;
    }
    const GridGeometry &g = m.grid;
    out.assign(g.voxelCount(), kNaN);
    const auto fill = [&](const auto &raw) {
        for (int k = 0; k < g.nk; ++k) {
            const float level = g.levels[k];
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const std::size_t col = g.columnIndex(i, j);
                    if (!m.water[col]) continue;
                    if (m.blankBelowBed && level > g.depth[col]) continue;
                    out[g.voxelIndex(i, j, k)] = m.pack.unpack(double(raw[m.stepIndex(i, j, k)]));
                }
        }
    };
    // Types a float holds exactly are read as floats (half the transient memory).
    if (ncFitsFloat(m.field().type)) {
        std::vector<float> raw(m.slabValues);
        m.file->readRaw(m.field(), start, m.count, raw.data(), what);
        fill(raw);
    } else {
        std::vector<double> raw(m.slabValues);
        m.file->readRaw(m.field(), start, m.count, raw.data(), what);
        fill(raw);
    }
    if (m.scoord.vtransform != 0) {
        // ROMS: each column's layers at their own depths (h, zeta of this step).
        std::vector<float> zeta;
        if (m.zeta) {
            const ColumnFrame frame{m.file.get(), m.layout.yDim,     m.layout.xDim,    g.nx,
                                    g.ny,         m.layout.flippedX, m.layout.flippedY};
            zeta = frame.read(*m.zeta, m.layout.timeDim, std::size_t(t));
        }
        const std::size_t stride = g.columnCount();
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t col = g.columnIndex(i, j);
                if (!m.water[col]) continue;
                const float z = zeta.empty() || !std::isfinite(zeta[col]) ? 0.f : zeta[col];
                resampleColumn(m.scoord, g.levels, g.depth[col], z, &out[g.voxelIndex(i, j, 0)],
                               stride);
            }
    }
}

std::vector<float> Dataset::readStep(int t) const {
    std::vector<float> out;
    readStep(t, out);
    return out;
}

VolumeGrid Dataset::readVolume(int t) const {
    VolumeGrid v;
    v.values = readStep(t);
    v.geometry = m_impl->grid;
    v.timeSeconds = m_impl->time.seconds[t];
    v.timeLabel = m_impl->time.labels[t];
    return v;
}

std::vector<VariableSummary> Dataset::variables(bool withRanges) const {
    std::vector<VariableSummary> r;
    for (const auto &v : m_impl->file->variables()) {
        VariableSummary s = summarize(*m_impl->file, v);
        if (withRanges) computeRange(*m_impl->file, v, s);
        r.push_back(std::move(s));
    }
    return r;
}

std::vector<std::string> Dataset::dataVariableNames() const { return dataVariables(*m_impl->file); }

FileSummary Dataset::summarizeFile(const std::string &path, bool withRanges) {
    const NcFile f(path);
    FileSummary s;
    s.path = path;
    for (const NcDim &d : f.dimensions()) s.dimensions.push_back({d.name, d.length, d.unlimited});
    for (const NcAttribute &a : f.globalAttributes())
        s.globalAttributes.push_back({a.name, a.value});
    for (const auto &v : f.variables()) {
        VariableSummary vs = summarize(f, v);
        if (withRanges) computeRange(f, v, vs);
        s.variables.push_back(std::move(vs));
    }
    s.unsupportedGrid = unstructuredMesh(f);
    return s;
}

void printDatasetWarnings(const Dataset &data, std::ostream &err) {
    static std::mutex mutex;
    static std::set<std::string> printed;
    const std::lock_guard<std::mutex> lock(mutex);
    for (const std::string &n : data.warnings()) {
        const std::string line = "lakecast: warning: '" + data.path() + "': " + n + "\n";
        if (printed.insert(line).second) err << line;
    }
    err.flush();
}

void requireWaterDepth(const Dataset &data, const std::string &depthOption,
                       const std::string &assumeOption) {
    const FieldLayout &l = data.layout();
    if (!l.depthNominal || data.grid().vertical != VerticalKind::Sigma) return;
    std::string names;
    for (const char *n : kDepthNames) names += std::string(names.empty() ? "" : ", ") + n;
    throw Error("'" + data.path() + "': variable '" + data.variable().name +
                "' is on sigma layers (fractions of the local water depth), but the file has "
                "no bathymetry variable, so the lake's depth is unknown (expected the "
                "coordinate's formula_terms depth, a variable with standard_name "
                "sea_floor_depth*, or one named " +
                names + "; found none); name the depth variable with " + depthOption +
                ", or give " + assumeOption +
                " to draw every water column that deep (a flat bed, not the lake's)");
}

}  // namespace lakecast
