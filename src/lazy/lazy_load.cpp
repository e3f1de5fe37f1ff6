// lazy_load.cpp -- the resolver behind the stubs that src/lazy/lazy_stubs.sh generates: the
// lakecast executable does not link GDAL, netCDF and Cairo at start-up (with their ~110
// dependencies the dynamic loader spent most of `lakecast --version` mapping and
// relocating them); the first call of any of their functions loads the library here.
#include <dlfcn.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

namespace {

/// One library's table, laid out by the generated assembly (.Ldesc).
struct LazyLibrary {
    const char *soname;
    const char *const *names;
    void **slots;
    unsigned long count;
    unsigned long loaded;
};

std::mutex &loadMutex() {
    static std::mutex m;
    return m;
}

/// What lakecast uses a library for and the Debian package that usually holds it
/// (libNAME.so.N is in libNAMEN, or libNAME-N when NAME ends in a digit), for the message.
std::string purposeOf(const std::string &soname) {
    struct Use {
        const char *prefix, *purpose;
    };
    static const Use uses[] = {{"libnetcdf.", "reading NetCDF files"},
                               {"libgdal.", "shorelines, bathymetry rasters and CRS names"},
                               {"libcairo.", "figures and text"},
                               {"libhwy.", "the SIMD ray marcher"}};
    for (const Use &u : uses)
        if (soname.rfind(u.prefix, 0) == 0) return u.purpose;
    return "this command";
}

std::string debianPackageOf(const std::string &soname) {
    const std::size_t so = soname.find(".so.");
    if (so == std::string::npos || so == 0) return "";
    const std::string name = soname.substr(0, so);
    std::string version = soname.substr(so + 4);
    version = version.substr(0, version.find('.'));
    if (version.empty()) return "";
    return name + (std::isdigit(static_cast<unsigned char>(name.back())) ? "-" : "") + version;
}

/// One message (which library, what for, what to install), exit status 2 as for any input
/// the machine cannot serve. No exception: the stub that called is assembly without unwind
/// information.
[[noreturn]] void fail(const char *sonameText, const char *symbol, const char *what) {
    const std::string soname = sonameText;
    const std::string package = debianPackageOf(soname);
    std::string message = "lakecast: error: cannot load the shared library " + soname +
                          " (lakecast loads it on first use, for " + purposeOf(soname) + ")";
    if (symbol)
        message += ": it lacks the function " + std::string(symbol) +
                   ", so it is not the version lakecast was built with";
    message += ": " + std::string(what ? what : "unknown dlopen error") + "\nInstall ";
    message += package.empty() ? "the package" : package + " (Debian/Ubuntu) or the package";
    message += " that provides " + soname +
               (symbol ? " in the version lakecast was built with" : "") +
               " (or point LD_LIBRARY_PATH at the folder that holds it).\n";
    std::fputs(message.c_str(), stderr);
    std::fflush(stderr);
    std::_Exit(2);
}

}  // namespace

/// Called by a stub's resolver with the library's table: dlopen it once and point every
/// slot at its function. Slots are written one pointer at a time (atomic on x86-64), so a
/// thread that reads a slot meanwhile either calls the real function or waits here.
extern "C" void lakecast_lazy_load(LazyLibrary *lib) {
    std::lock_guard<std::mutex> lock(loadMutex());
    if (__atomic_load_n(&lib->loaded, __ATOMIC_ACQUIRE)) return;
    // RTLD_GLOBAL as if linked: HDF5 filter plugins and GDAL drivers find their symbols.
    void *handle = dlopen(lib->soname, RTLD_NOW | RTLD_GLOBAL);
    if (!handle) fail(lib->soname, nullptr, dlerror());
    for (unsigned long i = 0; i < lib->count; ++i) {
        void *f = dlsym(handle, lib->names[i]);
        if (!f) fail(lib->soname, lib->names[i], dlerror());
        __atomic_store_n(&lib->slots[i], f, __ATOMIC_RELEASE);
    }
    if (const char *trace = std::getenv("LAKECAST_TRACE_LAZY"); trace && *trace)
        std::fprintf(stderr, "lakecast: loaded %s (%lu functions)\n", lib->soname, lib->count);
    __atomic_store_n(&lib->loaded, 1ul, __ATOMIC_RELEASE);
}
