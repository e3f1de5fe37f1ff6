// netcdf_file.cpp -- NcFile: the only place that calls netCDF-C.
#include "src/io/netcdf_file.h"

#include <netcdf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "geometry/error.h"

namespace lakecast {

std::size_t NcVar::valueCount() const {
    std::size_t n = 1;
    for (auto s : shape) n *= s;
    return n;
}

const char *ncTypeName(int t) {
    switch (t) {
        case NC_BYTE:
            return "byte";
        case NC_CHAR:
            return "char";
        case NC_SHORT:
            return "short";
        case NC_INT:
            return "int";
        case NC_FLOAT:
            return "float";
        case NC_DOUBLE:
            return "double";
        case NC_UBYTE:
            return "ubyte";
        case NC_USHORT:
            return "ushort";
        case NC_UINT:
            return "uint";
        case NC_INT64:
            return "int64";
        case NC_UINT64:
            return "uint64";
        case NC_STRING:
            return "string";
        default:
            return "other";
    }
}

bool ncIsNumeric(int t) { return t != NC_CHAR && t != NC_STRING && t > NC_NAT && t <= NC_UINT64; }

bool ncIsFloating(int t) { return t == NC_FLOAT || t == NC_DOUBLE; }

bool ncFitsFloat(int t) {
    return t == NC_BYTE || t == NC_UBYTE || t == NC_SHORT || t == NC_USHORT || t == NC_FLOAT;
}

std::string joinDims(const std::vector<std::string> &dims) {
    std::string r = "(";
    for (std::size_t i = 0; i < dims.size(); ++i) r += (i ? ", " : "") + dims[i];
    return r + ")";
}

std::string fmtNum(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

// ---- packing ------------------------------------------------------------------------

double Packing::unpackDouble(double raw) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (std::isnan(raw)) return nan;
    if (hasFill && raw == fill) return nan;
    for (double m : missing)
        if (raw == m) return nan;
    const double v = raw * scale + offset;
    const double cmp = rangeIsRaw ? raw : v;
    if (hasMin && cmp < vmin) return nan;
    if (hasMax && cmp > vmax) return nan;
    if (!std::isfinite(v)) return nan;
    return v;
}

namespace {

double defaultFill(int t, bool &has) {
    has = true;
    switch (t) {
        case NC_SHORT:
            return NC_FILL_SHORT;
        case NC_INT:
            return NC_FILL_INT;
        case NC_FLOAT:
            return double(NC_FILL_FLOAT);
        case NC_DOUBLE:
            return NC_FILL_DOUBLE;
        case NC_USHORT:
            return NC_FILL_USHORT;
        case NC_UINT:
            return NC_FILL_UINT;
        case NC_INT64:
            return double(NC_FILL_INT64);
        case NC_UINT64:
            return double(NC_FILL_UINT64);
        default:
            has = false;
            return 0.0;  // bytes: no default fill (as netCDF4-python)
    }
}

std::string humanBytes(double b) {
    char buf[64];
    if (b >= 1024.0 * 1024 * 1024)
        std::snprintf(buf, sizeof buf, "%.1f GiB", b / (1024.0 * 1024 * 1024));
    else if (b >= 1024.0 * 1024)
        std::snprintf(buf, sizeof buf, "%.1f MiB", b / (1024.0 * 1024));
    else
        std::snprintf(buf, sizeof buf, "%.0f bytes", b);
    return buf;
}

// ---- classic (CDF-1/2/5) header: a bounded walk before netCDF-C sees the file -------

/// Walks a classic header (the CDF-1/2/5 layout) before nc_open: netCDF-C trusts the
/// counts and lengths it finds and allocates from them before it notices that the file is
/// too short (a corrupt 1 KB header made it allocate 17 GB). Here every list count, name
/// length, attribute length and dimension count must fit in the bytes that are left in the
/// file, and names are at most NC_MAX_NAME bytes; memory is O(variables), reads stay inside
/// the header. Afterwards requiredBytes() tells where the last variable's data ends.
class ClassicHeader {
  public:
    ClassicHeader(const std::string &path, std::uint64_t fileSize)
        : m_path(path), m_size(fileSize), in(path, std::ios::binary) {}

    /// Throws lakecast::Error for a header that cannot be right: a count or length beyond
    /// the end of the file, a name longer than NC_MAX_NAME, a dimension id that does not
    /// exist, an unknown list tag or type. (Stopping at an unknown type and leaving the rest
    /// to netCDF-C is not safe: it read on and allocated 1.9 GB from a later field.) Returns
    /// false only for a file that is not CDF-1/2/5 at all.
    bool walk() {
        char magic[4];
        if (!in.read(magic, 4) || magic[0] != 'C' || magic[1] != 'D' || magic[2] != 'F')
            return false;
        m_pos = 4;
        const int version = magic[3];
        if (version != 1 && version != 2 && version != 5) return false;
        cdf5 = version == 5;
        offset64 = version != 1;
        m_format = "CDF-" + std::to_string(version);
        m_numrecs = cdf5 ? u64("the record count") : u32("the record count");
        m_streaming = !cdf5 && m_numrecs == 0xFFFFFFFFu;

        // Dimensions: a name and a length each.
        std::uint64_t n = 0;
        list(0x0A, "dimension", nameMin() + countSize(), n);
        for (std::uint64_t d = 0; d < n; ++d) {
            (void)name("the name of dimension " + std::to_string(d));
            const std::uint64_t len = count("the length of dimension " + std::to_string(d));
            if (len == 0) m_recDim = std::int64_t(d);
            m_dimLen.push_back(len);
        }
        attributes("global attribute");

        // Variables: name, dimension ids, attributes, type, vsize, begin.
        const std::uint64_t varMin =
            nameMin() + countSize() + 4 + countSize() + 4 + countSize() + (offset64 ? 8 : 4);
        list(0x0B, "variable", varMin, n);
        for (std::uint64_t i = 0; i < n; ++i) {
            Var v;
            v.name = name("the name of variable " + std::to_string(i));
            const std::string what = "variable '" + v.name + "'";
            const std::uint64_t nd = count(what + ": the number of dimensions");
            fits(nd, countSize(), what + " declares " + std::to_string(nd) + " dimensions");
            std::uint64_t elems = 1;
            for (std::uint64_t d = 0; d < nd; ++d) {
                const std::uint64_t id = count(what + ": a dimension id");
                if (id >= m_dimLen.size())
                    fail(what + " uses dimension id " + std::to_string(id) +
                         " (expected an id below " + std::to_string(m_dimLen.size()) +
                         ", the number of dimensions)");
                if (d == 0 && std::int64_t(id) == m_recDim)
                    v.rec = true;
                else
                    elems = mulSat(elems, m_dimLen[id]);
            }
            attributes(what + ": attribute");
            const std::uint32_t type = u32(what + ": the type");
            if (typeSize(type) == 0) badType(type, what);
            v.vsize = count(what + ": the size");
            v.begin = offset64 ? u64(what + ": the data offset") : u32(what + ": the data offset");
            v.bytes = mulSat(elems, typeSize(type));
            m_vars.push_back(std::move(v));
        }
        return true;
    }

    /// Bytes the data section needs (0: unknown, e.g. a streamed file's record count).
    std::uint64_t requiredBytes(std::string &lastVar) const {
        if (m_streaming) return 0;
        std::uint64_t recSize = 0, recVars = 0;
        for (const Var &v : m_vars)
            if (v.rec) {
                recSize = addSat(recSize, v.vsize);
                ++recVars;
            }
        if (recVars == 1)
            for (const Var &v : m_vars)
                if (v.rec) recSize = v.bytes;  // a single record variable is not padded
        std::uint64_t need = 0;
        for (const Var &v : m_vars) {
            std::uint64_t end = 0;
            if (!v.rec)
                end = addSat(v.begin, v.bytes);
            else if (m_numrecs > 0)
                end = addSat(addSat(v.begin, mulSat(m_numrecs - 1, recSize)), v.bytes);
            else
                end = v.begin;  // no records yet: the offset must still be inside the file
            if (end > need) {
                need = end;
                lastVar = v.name;
            }
        }
        return need;
    }

    const std::string &format() const { return m_format; }

  private:
    struct Var {
        std::string name;
        bool rec = false;
        std::uint64_t bytes = 0, vsize = 0, begin = 0;
    };
    std::string m_path;
    std::uint64_t m_size = 0;
    std::ifstream in;
    std::uint64_t m_pos = 0;  // bytes consumed so far
    bool cdf5 = false, offset64 = false, m_streaming = false;
    std::string m_format;
    std::uint64_t m_numrecs = 0;
    std::int64_t m_recDim = -1;
    std::vector<std::uint64_t> m_dimLen;
    std::vector<Var> m_vars;

    static std::uint64_t mulSat(std::uint64_t a, std::uint64_t b) {
        if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a)
            return std::numeric_limits<std::uint64_t>::max();
        return a * b;
    }
    static std::uint64_t addSat(std::uint64_t a, std::uint64_t b) {
        return b > std::numeric_limits<std::uint64_t>::max() - a
                   ? std::numeric_limits<std::uint64_t>::max()
                   : a + b;
    }
    std::uint64_t remaining() const { return m_size > m_pos ? m_size - m_pos : 0; }
    std::uint64_t countSize() const { return cdf5 ? 8 : 4; }
    std::uint64_t nameMin() const { return countSize(); }  // an empty name: its length only

    [[noreturn]] void fail(const std::string &what) const {
        throw Error("'" + m_path + "': corrupt classic NetCDF header (" + m_format + "): " + what +
                    "; the file is damaged or was not written completely");
    }
    /// `n` items of `unit` bytes each must fit in what is left of the file (called right
    /// after reading the count n, whose offset the message names).
    void fits(std::uint64_t n, std::uint64_t unit, const std::string &what) const {
        if (unit == 0 || n <= remaining() / unit) return;
        fail(what + " at byte " + std::to_string(m_pos - countSize()) + " (at least " +
             humanBytes(double(n) * double(unit)) + "), but only " + std::to_string(remaining()) +
             " bytes follow in the " + std::to_string(m_size) +
             "-byte file (expected counts and lengths that fit in the file)");
    }
    void readExact(unsigned char *b, std::uint64_t n, const std::string &what) {
        if (n > remaining() || !in.read(reinterpret_cast<char *>(b), std::streamsize(n)))
            fail("the header ends at byte " + std::to_string(m_size) + ", inside " + what +
                 " at byte " + std::to_string(m_pos) + " (expected " + std::to_string(n) +
                 " more bytes)");
        m_pos += n;
    }
    std::uint32_t u32(const std::string &what) {
        unsigned char b[4];
        readExact(b, 4, what);
        return (std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) |
               (std::uint32_t(b[2]) << 8) | b[3];
    }
    std::uint64_t u64(const std::string &what) {
        const std::uint64_t hi = u32(what);
        return (hi << 32) | u32(what);
    }
    std::uint64_t count(const std::string &what) { return cdf5 ? u64(what) : u32(what); }
    void skip(std::uint64_t n, const std::string &what) {
        if (n > remaining()) readExact(nullptr, n, what);  // fails with the message
        in.seekg(std::streamoff(n), std::ios::cur);
        m_pos += n;
    }
    static std::uint64_t typeSize(std::uint32_t t) {
        switch (t) {
            case NC_BYTE:
            case NC_CHAR:
            case NC_UBYTE:
                return 1;
            case NC_SHORT:
            case NC_USHORT:
                return 2;
            case NC_INT:
            case NC_FLOAT:
            case NC_UINT:
                return 4;
            case NC_DOUBLE:
            case NC_INT64:
            case NC_UINT64:
                return 8;
            default:
                return 0;
        }
    }
    static std::uint64_t pad4(std::uint64_t n) { return (n + 3) / 4 * 4; }
    /// A list header: its tag (or 0 for an absent list) and its count, which must fit.
    void list(std::uint32_t tag, const std::string &item, std::uint64_t itemMin, std::uint64_t &n) {
        const std::uint32_t t = u32("the " + item + " list's tag");
        n = count("the " + item + " list's length");
        if (t != 0 && t != tag) {
            char found[16], want[16];
            std::snprintf(found, sizeof found, "0x%X", unsigned(t));
            std::snprintf(want, sizeof want, "0x%X", unsigned(tag));
            fail("the " + item + " list at byte " + std::to_string(m_pos - 4 - countSize()) +
                 " starts with the tag " + found + " (expected " + want + ", or 0 for none)");
        }
        fits(n, itemMin,
             "the " + item + " list declares " + std::to_string(n) + " entries of " +
                 std::to_string(itemMin) + "+ bytes");
    }
    std::string name(const std::string &what) {
        const std::uint64_t len = count(what + "'s length");
        if (len > NC_MAX_NAME)
            fail(what + " is " + std::to_string(len) + " bytes long at byte " +
                 std::to_string(m_pos - countSize()) + " (expected at most " +
                 std::to_string(NC_MAX_NAME) + " bytes)");
        std::string s(pad4(len), '\0');
        readExact(reinterpret_cast<unsigned char *>(s.data()), s.size(), what);
        s.resize(len);
        return s;
    }
    void attributes(const std::string &what) {
        std::uint64_t n = 0;
        list(0x0C, what, nameMin() + 4 + countSize(), n);
        for (std::uint64_t a = 0; a < n; ++a) {
            const std::string att = what + " '" + name(what + " " + std::to_string(a)) + "'";
            const std::uint32_t type = u32(att + ": its type");
            const std::uint64_t sz = typeSize(type);
            if (sz == 0) badType(type, att);
            const std::uint64_t len = count(att + ": its length");
            fits(
                len, sz,
                att + " declares " + std::to_string(len) + " " + ncTypeName(int(type)) + " values");
            skip(pad4(len * sz), att + "'s values");
        }
    }
    [[noreturn]] void badType(std::uint32_t type, const std::string &what) const {
        fail(what + " has the type " + std::to_string(type) + " at byte " +
             std::to_string(m_pos - 4) +
             " (expected a classic type: 1-6, or 7-11 in CDF-5; 12 = string is netCDF-4 only)");
    }
};

}  // namespace

// ---- NcFile -------------------------------------------------------------------------

NcFile::NcFile(const std::string &filePath) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(filePath, ec))
        throw Error("'" + filePath + "': file not found (expected a NetCDF dataset)");
    if (fs::is_directory(filePath, ec))
        throw Error("'" + filePath + "': is a directory (expected a NetCDF file)");
    char magic[4] = {0, 0, 0, 0};
    {
        std::ifstream probe(filePath, std::ios::binary);
        if (!probe) throw Error("'" + filePath + "': cannot be read (permission denied?)");
        probe.read(magic, 4);
    }
    const auto size = fs::file_size(filePath, ec);
    m_path = filePath;
    if (magic[0] == 'C' && magic[1] == 'D' && magic[2] == 'F') {
        // Classic: check the header's counts against the file's size before netCDF-C
        // allocates from them, and that the data section is complete.
        ClassicHeader header(filePath, std::uint64_t(size));
        std::string lastVar;
        const std::uint64_t need = header.walk() ? header.requiredBytes(lastVar) : 0;
        if (need > size)
            throw Error(where() + ": truncated classic NetCDF file (the header implies " +
                        std::to_string(need) + " bytes, up to the end of variable '" + lastVar +
                        "'; found " + std::to_string(size) + " bytes)");
    }
    const int st = nc_open(filePath.c_str(), NC_NOWRITE, &m_nc);
    if (st != NC_NOERR) {
        m_nc = -1;
        const bool hdf5 =
            magic[0] == '\x89' && magic[1] == 'H' && magic[2] == 'D' && magic[3] == 'F';
        const bool classic = magic[0] == 'C' && magic[1] == 'D' && magic[2] == 'F';
        if (st == NC_EHDFERR || (hdf5 && st != NC_ENOTBUILT))
            throw Error("'" + filePath +
                        "': not a readable netCDF-4 file (expected a complete HDF5 file; found " +
                        humanBytes(double(size)) +
                        " that the HDF5 layer cannot read: a damaged or truncated file?; "
                        "netCDF-C says: " +
                        nc_strerror(st) + ")");
        if (classic)
            throw Error("'" + filePath +
                        "': not a readable classic NetCDF file (expected a complete CDF header; "
                        "found " +
                        humanBytes(double(size)) +
                        ": a damaged or truncated file?; netCDF-C says: " + nc_strerror(st) + ")");
        if (st == NC_ENOTNC || st == NC_ENOTBUILT)
            throw Error("'" + filePath +
                        "': not a NetCDF file (expected netCDF-3 or netCDF-4/HDF5; "
                        "netCDF-C says: " +
                        nc_strerror(st) + ")");
        throw Error("'" + filePath + "': cannot open as NetCDF: " + nc_strerror(st));
    }
    nc_inq_format(m_nc, &m_format);
    m_global.id = NC_GLOBAL;
    int ndims = 0, nvars = 0, ngatts = 0, unlim = -1;
    check(nc_inq(m_nc, &ndims, &nvars, &ngatts, &unlim), "reading the header");
    std::vector<int> unlimIds(NC_MAX_DIMS);
    int nunlim = 0;
    nc_inq_unlimdims(m_nc, &nunlim, unlimIds.data());
    std::vector<int> dimIds(std::max(ndims, 1));
    nc_inq_dimids(m_nc, &ndims, dimIds.data(), 0);
    std::map<int, std::pair<std::string, std::size_t>> dimInfo;
    std::set<std::string> dimNames, varNames;  // netCDF names are unique; a corrupt header's not
    for (int d = 0; d < ndims; ++d) {
        char name[NC_MAX_NAME + 1];
        std::size_t len = 0;
        check(nc_inq_dim(m_nc, dimIds[d], name, &len), "reading dimensions");
        NcDim s{name, len, false};
        for (int u = 0; u < nunlim; ++u) s.unlimited |= unlimIds[u] == dimIds[d];
        dimInfo[dimIds[d]] = {name, len};
        if (!dimNames.insert(s.name).second)
            throw Error(where() + ": corrupt header: two dimensions are named '" + s.name +
                        "' (expected unique dimension names)");
        m_dims.push_back(s);
    }
    for (int a = 0; a < ngatts; ++a) {
        char name[NC_MAX_NAME + 1];
        nc_inq_attname(m_nc, NC_GLOBAL, a, name);
        NcVar global;
        global.id = NC_GLOBAL;
        m_globals.push_back({name, attAsText(global, name)});
    }
    for (int v = 0; v < nvars; ++v) {
        NcVar var;
        var.id = v;
        char name[NC_MAX_NAME + 1];
        int nd = 0;
        nc_type type = NC_NAT;
        check(nc_inq_var(m_nc, v, name, &type, &nd, nullptr, nullptr), "reading variables");
        var.name = name;
        var.type = type;
        if (!varNames.insert(var.name).second)
            throw Error(where() + ": corrupt header: two variables are named '" + var.name +
                        "' (expected unique variable names)");
        std::vector<int> ids(std::size_t(std::max(nd, 0)));
        if (nd) nc_inq_vardimid(m_nc, v, ids.data());
        for (int id : ids) {
            var.dims.push_back(dimInfo[id].first);
            var.shape.push_back(dimInfo[id].second);
        }
        m_vars.push_back(std::move(var));
    }
}

NcFile::~NcFile() {
    if (m_nc >= 0) nc_close(m_nc);
}

std::string NcFile::where(const std::string &var) const {
    return var.empty() ? "'" + m_path + "'" : "'" + m_path + "': variable '" + var + "'";
}

void NcFile::check(int status, const std::string &what) const {
    if (status != NC_NOERR) throw Error(where() + ": " + what + ": " + nc_strerror(status));
}

const NcVar *NcFile::find(const std::string &name) const {
    for (const auto &v : m_vars)
        if (v.name == name) return &v;
    return nullptr;
}

const NcVar *NcFile::coordinateOf(const std::string &dim) const {
    const NcVar *v = find(dim);
    return (v && v->dims.size() == 1 && v->dims[0] == dim) ? v : nullptr;
}

bool NcFile::hasAtt(const NcVar &v, const char *name) const {
    return nc_inq_att(m_nc, v.id, name, nullptr, nullptr) == NC_NOERR;
}

std::string NcFile::attText(const NcVar &v, const char *name) const {
    nc_type t;
    std::size_t len;
    if (nc_inq_att(m_nc, v.id, name, &t, &len) != NC_NOERR) return {};
    if (t == NC_CHAR) {
        std::string s(len, '\0');
        if (len) nc_get_att_text(m_nc, v.id, name, s.data());
        while (!s.empty() && s.back() == '\0') s.pop_back();
        return s;
    }
    if (t == NC_STRING && len >= 1) {
        std::vector<char *> p(len);
        nc_get_att_string(m_nc, v.id, name, p.data());
        std::string s = p[0] ? p[0] : "";
        nc_free_string(len, p.data());
        return s;
    }
    return {};
}

std::string NcFile::attLower(const NcVar &v, const char *name) const {
    std::string s = attText(v, name);
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool NcFile::attDoubles(const NcVar &v, const char *name, std::vector<double> &out,
                        int *type) const {
    nc_type t;
    std::size_t len;
    if (nc_inq_att(m_nc, v.id, name, &t, &len) != NC_NOERR || !ncIsNumeric(t) || len == 0)
        return false;
    out.resize(len);
    if (nc_get_att_double(m_nc, v.id, name, out.data()) != NC_NOERR) return false;
    if (type) *type = t;
    return true;
}

std::string NcFile::attAsText(const NcVar &v, const char *name) const {
    nc_type t;
    std::size_t len;
    if (nc_inq_att(m_nc, v.id, name, &t, &len) != NC_NOERR) return {};
    if (t == NC_CHAR || t == NC_STRING) return attText(v, name);
    std::vector<double> d;
    if (!attDoubles(v, name, d)) return {};
    std::string s;
    for (std::size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + fmtNum(d[i]);
    return s;
}

Packing NcFile::packing(const NcVar &var) const {
    Packing p;
    const int varType = var.type;
    std::vector<double> v;
    int packType = varType;
    if (attDoubles(var, "scale_factor", v, &packType)) {
        if (!(v[0] != 0.0) || !std::isfinite(v[0]))
            throw Error(where(var.name) +
                        ": scale_factor must be a finite non-zero number, found " + fmtNum(v[0]));
        p.scale = v[0];
        p.packed = true;
    }
    int offType = varType;
    if (attDoubles(var, "add_offset", v, &offType)) {
        if (!std::isfinite(v[0]))
            throw Error(where(var.name) + ": add_offset must be a finite number, found " +
                        fmtNum(v[0]));
        p.offset = v[0];
        p.packed = true;
        if (packType == varType) packType = offType;
    }
    int ft;
    if (attDoubles(var, "_FillValue", v, &ft)) {
        if (ft == varType) {
            p.hasFill = true;
            p.fill = v[0];
        } else {
            // ROMS writes a float _FillValue on short variables; it cannot apply to the
            // stored values, so (like netCDF4-python) it is ignored.
            p.note = std::string("_FillValue (") + ncTypeName(ft) + " " + fmtNum(v[0]) +
                     ") ignored: it cannot apply to a " + ncTypeName(varType) + " variable";
        }
    } else {
        p.fill = defaultFill(varType, p.hasFill);
    }
    if (attDoubles(var, "missing_value", v, &ft)) {
        if (ft == varType || !p.packed)
            p.missing = v;
        else
            for (double m : v) p.missing.push_back((m - p.offset) / p.scale);
    }
    // CF: valid_* are in packed units when they have the variable's type, else unpacked.
    int rt = varType;
    if (attDoubles(var, "valid_range", v, &rt) && v.size() >= 2) {
        p.hasMin = p.hasMax = true;
        p.vmin = v[0];
        p.vmax = v[1];
    } else {
        int t1 = varType, t2 = varType;
        if (attDoubles(var, "valid_min", v, &t1)) {
            p.hasMin = true;
            p.vmin = v[0];
            rt = t1;
        }
        if (attDoubles(var, "valid_max", v, &t2)) {
            p.hasMax = true;
            p.vmax = v[0];
            rt = t2;
        }
    }
    p.rangeIsRaw = !p.packed || rt == varType;
    return p;
}

void NcFile::limitChunkCache(const NcVar &v) const {
    int storage = 0;
    std::vector<std::size_t> chunk(v.shape.size(), 0);
    if (chunk.empty() || nc_inq_var_chunking(m_nc, v.id, &storage, chunk.data()) != NC_NOERR ||
        storage != NC_CHUNKED)
        return;
    std::size_t typeSize = 0;
    if (nc_inq_type(m_nc, v.type, nullptr, &typeSize) != NC_NOERR) return;
    std::size_t bytes = typeSize;
    for (std::size_t c : chunk) bytes *= std::max<std::size_t>(c, 1);
    const std::size_t cache = std::max<std::size_t>(std::size_t(1) << 20, bytes + bytes / 8);
    nc_set_var_chunk_cache(m_nc, v.id, cache, 101, 0.75f);
}

void NcFile::readRaw(const NcVar &v, const std::vector<std::size_t> &start,
                     const std::vector<std::size_t> &count, double *out,
                     const std::string &what) const {
    std::size_t n = 1;
    for (auto c : count) n *= c;
    if (n == 0) return;
    check(nc_get_vara_double(m_nc, v.id, start.data(), count.data(), out),
          what.empty() ? "reading variable '" + v.name + "'" : what);
}

void NcFile::readRaw(const NcVar &v, const std::vector<std::size_t> &start,
                     const std::vector<std::size_t> &count, float *out,
                     const std::string &what) const {
    std::size_t n = 1;
    for (auto c : count) n *= c;
    if (n == 0) return;
    check(nc_get_vara_float(m_nc, v.id, start.data(), count.data(), out),
          what.empty() ? "reading variable '" + v.name + "'" : what);
}

std::vector<double> NcFile::readUnpacked(const NcVar &v, const std::vector<std::size_t> &start,
                                         const std::vector<std::size_t> &count) const {
    std::size_t n = 1;
    for (auto c : count) n *= c;
    std::vector<double> raw(n);
    readRaw(v, start, count, raw.data());
    const Packing p = packing(v);
    for (double &r : raw) r = p.unpackDouble(r);
    return raw;
}

std::vector<double> NcFile::readAll(const NcVar &v) const {
    return readUnpacked(v, std::vector<std::size_t>(v.shape.size(), 0), v.shape);
}

std::vector<float> NcFile::readAllFloat(const NcVar &v) const {
    const auto d = readAll(v);
    return std::vector<float>(d.begin(), d.end());
}

double NcFile::readScalar(const NcVar &v) const {
    const auto r = readUnpacked(v, std::vector<std::size_t>(v.shape.size(), 0),
                                std::vector<std::size_t>(v.shape.size(), 1));
    return r.empty() ? std::nan("") : r[0];
}

}  // namespace lakecast
