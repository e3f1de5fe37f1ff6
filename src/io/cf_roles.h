// cf_roles.h -- which dimension of a field is time, layer, y or x (CF axis roles), and
// which variable is the field. The candidate names are data (kRoleNames, ...), not code.
#pragma once

#include <string>
#include <vector>

#include "src/io/netcdf_file.h"

namespace lakecast {

enum class Role { None, Time, Layer, Y, X };

/// Lower-case dimension names taken as each role when no attribute says otherwise, and
/// prefixes (ROMS eta_*, xi_*, s_*).
struct RoleNames {
    Role role;
    std::vector<const char *> names;
    std::vector<const char *> prefixes;
};
extern const std::vector<RoleNames> kRoleNames;

/// Candidate variable names (lower case) for a role of a 2D variable on the grid.
extern const std::vector<const char *> kMaskNames;
extern const std::vector<const char *> kDepthNames;
extern const std::vector<const char *> kLonLatNames;  // 2D lon/lat, tried after `coordinates`

std::string lowerCase(std::string s);
bool startsWith(const std::string &s, const char *prefix);
bool inNames(const std::string &s, const std::vector<const char *> &names);
bool isDegreesEast(const std::string &units);
bool isDegreesNorth(const std::string &units);
/// 1 for metres, 1000 for kilometres, 0 for anything else.
double metresPerUnit(const std::string &units);
/// Sigma/s-coordinate standard names (CF Appendix D).
bool isSigmaLikeName(const std::string &standardName);

/// The role of one dimension: its coordinate variable's axis, standard_name, units or
/// positive attribute, else its name.
Role roleOfDim(const NcFile &file, const std::string &dim);

/// The chosen field and the role of each of its dimensions.
struct FieldChoice {
    const NcVar *field = nullptr;
    std::vector<Role> roles;  // per field dim
    std::string dimOf(Role r) const;
    std::size_t lenOf(Role r) const;  // 1 when absent
};

/// The field named (name, standard_name, then case-insensitive) or, for an empty name,
/// the best-scoring 3D/4D field. Throws lakecast::Error listing the available fields.
FieldChoice chooseField(const NcFile &file, const std::string &name);

/// "a(t, k, y, x), ...; other data variables: ..." as listed in error messages.
std::string availableFields(const NcFile &file);
std::vector<std::string> dataVariables(const NcFile &file);

}  // namespace lakecast
