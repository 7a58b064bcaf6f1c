/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/servo, a stress servo that moves box lengths and
   dilates the grains affinely with them.

     fix ID all granular/wet/servo PRESSURE dim TARGET [dim TARGET ...] rate RATE band BAND

   PRESSURE = ID of a compute pressure; dim = x, y or z; TARGET = the stress to hold along dim
   (same units and sign as the pressure: compression positive); RATE = the largest strain rate
   of a box length (1/time; 0 holds the lengths); BAND = the stress error at which that rate is reached. TARGET,
   RATE and BAND are numbers or v_name (equal-style variables, evaluated every step). At the
   end of each step the fix reads the stress and sets the strain rate of each controlled length,
     (1/L) dL/dt = RATE * clamp((sigma_dd - TARGET) / BAND, -1, 1);
   on the next step, once the grains have moved (post_integrate, before the forces), L changes
   by L * rate * dt about the box centre and every grain's coordinate along dim is rescaled with
   it (the grain keeps its place in box fractions): the whole packing dilates, not only the
   layer at the periodic boundary. The box, the positions and the forces at the end of a step
   thus belong together, so that a run split by 'run' boundaries or restart files (write_restart
   or restart N) is the unbroken run: the rates set at the end of the last step are written to
   restart files and used by the fix of the same ID that reads them. The first step after the
   fix is defined moves nothing. Velocities are not changed (as fix deform's remap x): the
   Lees-Edwards velocity shift of a shear (fix granular/wet/shear) is along x only.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(granular/wet/servo,FixGranularWetServo);
// clang-format on
#else

#ifndef LMP_FIX_GRANULAR_WET_SERVO_H
#define LMP_FIX_GRANULAR_WET_SERVO_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixGranularWetServo : public Fix {
 public:
  FixGranularWetServo(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_integrate() override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  // a number, or an equal-style variable evaluated when asked
  struct Value {
    double number = 0.0;
    std::string variable;
    int index = -1;
  };
  Value parse_value(const char *keyword, const char *text);
  double value_of(Value &v);
  void resolve(Value &v, const char *keyword);

  std::string pressure_id;
  class Compute *pressure;
  std::vector<int> dims;
  std::vector<Value> targets;
  Value rate, band;
  double pending_rate[3];    // (1/L) dL/dt of x, y, z set at the last end of step (1/time)
};

}    // namespace LAMMPS_NS

#endif
#endif
