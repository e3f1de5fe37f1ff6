// lazy_load.cpp -- the resolver behind the stubs that src/lazy/lazy_stubs.sh generates: the
// lakecast executable does not link GDAL, netCDF and Cairo at start-up (with their ~110
// dependencies the dynamic loader spent most of `lakecast --version` mapping and
// relocating them); the first call of any of their functions loads the library here.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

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

[[noreturn]] void fail(const char *soname, const char *what) {
    std::fprintf(stderr, "lakecast: internal error: cannot load %s: %s\n", soname,
                 what ? what : "unknown dlopen error");
    std::fflush(stderr);
    std::_Exit(1);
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
    if (!handle) fail(lib->soname, dlerror());
    for (unsigned long i = 0; i < lib->count; ++i) {
        void *f = dlsym(handle, lib->names[i]);
        if (!f) fail(lib->soname, dlerror());
        __atomic_store_n(&lib->slots[i], f, __ATOMIC_RELEASE);
    }
    if (const char *trace = std::getenv("LAKECAST_TRACE_LAZY"); trace && *trace)
        std::fprintf(stderr, "lakecast: loaded %s (%lu functions)\n", lib->soname, lib->count);
    __atomic_store_n(&lib->loaded, 1ul, __ATOMIC_RELEASE);
}
