// LeakSanitizer suppressions linked into every fuzz target and corpus replay.
// GDAL's HDF4 driver (reached when an ".img" or unknown file opened by name is not one of
// our formats; the image targets read from memory, which never goes to GDAL, so it is kept
// for targets that open files)
// initialises HDF4's global file and atom tables (HTPstart, tbbtdmake in libdfalt) on its
// first open and never frees them. The amount is the same after 1 or 20 opens of the same
// input, so it is a one-time allocation of a third-party library, not a leak per file.
// Anything allocated by our own code is still reported.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libdfalt.so\n"
         "leak:libmfhdfalt.so\n";
}
