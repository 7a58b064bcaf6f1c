/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: an error found by one MPI rank, that every user sees.

   LAMMPS's error->one writes its message to the rank's screen and log file, which only rank 0
   has: an error found on another rank ended the job with an MPI abort and no ERROR line. This
   writes the message to that rank's standard error too (mpirun forwards it), then calls
   error->one. Use it instead of error->one in the package.
------------------------------------------------------------------------- */

#ifndef LMP_GRANULAR_WET_RANK_ERROR_H
#define LMP_GRANULAR_WET_RANK_ERROR_H

#include "comm.h"
#include "error.h"
#include "lammps.h"

#include <cstdio>
#include <string>

namespace granular_wet {

template <typename... Args>
[[noreturn]] void rank_error(LAMMPS_NS::LAMMPS *lmp, const std::string &file, int line,
                             const std::string &format, Args &&...args)
{
  const std::string message = fmt::vformat(format, fmt::make_format_args(args...));
  if (lmp->comm->me != 0) {
    std::fprintf(stderr, "ERROR on proc %d: %s (%s:%d)\n", lmp->comm->me, message.c_str(),
                 file.c_str(), line);
    std::fflush(stderr);
  }
  lmp->error->one(file, line, "{}", message);
  throw;    // not reached: error->one does not return
}

}    // namespace granular_wet

#endif
