// netcdf_file.h -- one open NetCDF file: RAII handle, header, attributes, packing and
// hyperslab reads. netCDF-C stays in netcdf_file.cpp (types are plain ints here).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace lakecast {

/// One variable of the header.
struct NcVar {
    int id = -1;
    std::string name;
    int type = 0;  // nc_type
    std::vector<std::string> dims;
    std::vector<std::size_t> shape;
    std::size_t valueCount() const;
};

struct NcDim {
    std::string name;
    std::size_t length = 0;
    bool unlimited = false;
};

struct NcAttribute {
    std::string name, value;  // value as text (numbers joined by ", ")
};

/// How raw values of one variable become physical values (NaN = invalid): CF
/// scale_factor/add_offset, _FillValue (or the type's default fill), missing_value and
/// valid_min/valid_max/valid_range (in packed units when of the variable's type).
struct Packing {
    double scale = 1.0, offset = 0.0;
    bool packed = false;
    bool hasFill = false;
    double fill = 0.0;
    std::vector<double> missing;
    bool hasMin = false, hasMax = false;
    double vmin = 0.0, vmax = 0.0;
    bool rangeIsRaw = true;
    std::string note;  // e.g. "_FillValue (float -1e+37) ignored: ..."

    double unpackDouble(double raw) const;
    float unpack(double raw) const { return float(unpackDouble(raw)); }
};

const char *ncTypeName(int type);
bool ncIsNumeric(int type);
bool ncIsFloating(int type);  // float or double
/// True for types whose every value a float holds exactly (byte, short, ushort, float).
bool ncFitsFloat(int type);
std::string joinDims(const std::vector<std::string> &dims);
std::string fmtNum(double v);

/// An open NetCDF file (read only). Every error is a lakecast::Error naming the file.
class NcFile {
  public:
    /// Opens and reads the header; a missing, unreadable, non-NetCDF or truncated file
    /// throws lakecast::Error.
    explicit NcFile(const std::string &path);
    ~NcFile();
    NcFile(const NcFile &) = delete;
    NcFile &operator=(const NcFile &) = delete;

    const std::string &path() const { return m_path; }
    const std::vector<NcVar> &variables() const { return m_vars; }
    const std::vector<NcDim> &dimensions() const { return m_dims; }
    const std::vector<NcAttribute> &globalAttributes() const { return m_globals; }

    /// "'path'" or "'path': variable 'v'" -- the start of every message.
    std::string where(const std::string &var = {}) const;
    /// Throws lakecast::Error(where() + ": " + what + ": " + netCDF's message) on failure.
    void check(int status, const std::string &what) const;

    const NcVar *find(const std::string &name) const;
    /// A pseudo-variable whose attributes are the global attributes.
    const NcVar &globalVariable() const { return m_global; }
    /// The 1D coordinate variable of a dimension (same name), or nullptr.
    const NcVar *coordinateOf(const std::string &dim) const;

    bool hasAtt(const NcVar &v, const char *name) const;
    /// A text attribute ("" if absent or not text).
    std::string attText(const NcVar &v, const char *name) const;
    std::string attLower(const NcVar &v, const char *name) const;
    /// A numeric attribute; false if absent or not numeric. type: its nc_type.
    bool attDoubles(const NcVar &v, const char *name, std::vector<double> &out,
                    int *type = nullptr) const;
    /// Any attribute as text (numbers joined by ", ").
    std::string attAsText(const NcVar &v, const char *name) const;

    Packing packing(const NcVar &v) const;

    /// Raw (packed) values of the hyperslab start/count, as doubles.
    void readRaw(const NcVar &v, const std::vector<std::size_t> &start,
                 const std::vector<std::size_t> &count, double *out,
                 const std::string &what = {}) const;
    /// Raw values as floats (exact only when ncFitsFloat(v.type)).
    void readRaw(const NcVar &v, const std::vector<std::size_t> &start,
                 const std::vector<std::size_t> &count, float *out,
                 const std::string &what = {}) const;
    /// The hyperslab unpacked, NaN invalid.
    std::vector<double> readUnpacked(const NcVar &v, const std::vector<std::size_t> &start,
                                     const std::vector<std::size_t> &count) const;
    /// The whole variable unpacked (coordinates: doubles keep UTM northings exact).
    std::vector<double> readAll(const NcVar &v) const;
    std::vector<float> readAllFloat(const NcVar &v) const;
    /// The first value unpacked (NaN if none).
    double readScalar(const NcVar &v) const;
    /// For a variable read one step at a time and never again: caps its HDF5 chunk cache
    /// at one chunk (at least 1 MiB), so memory does not grow over a long series towards the
    /// library default (16 MiB per variable). No-op for classic files / contiguous storage.
    void limitChunkCache(const NcVar &v) const;

  private:
    std::string m_path;
    int m_nc = -1;
    int m_format = 0;
    std::vector<NcVar> m_vars;
    NcVar m_global;
    std::vector<NcDim> m_dims;
    std::vector<NcAttribute> m_globals;
};

}  // namespace lakecast
