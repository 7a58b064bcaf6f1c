/* -*- c++ -*- ----------------------------------------------------------
   GRANULAR-WET package: fix granular/wet/servo, a stress servo that moves box lengths and
   dilates the grains affinely with them.

     fix ID all granular/wet/servo PRESSURE dim TARGET [dim TARGET ...] rate RATE band BAND

   PRESSURE = ID of a compute pressure; dim = x, y or z; TARGET = the stress to hold along dim
   (same units and sign as the pressure: compression positive); RATE = the largest strain rate
   of a box length (1/time; 0 holds the lengths); BAND = the stress error at which that rate is reached. TARGET,
   RATE and BAND are numbers or v_name (equal-style variables, evaluated every step). Every
   step, after the integration (end_of_step), each controlled length L changes by
     dL = L * RATE * clamp((sigma_dd - TARGET) / BAND, -1, 1) * dt
   about the box centre, and every grain's coordinate along dim is rescaled with it (the grain
   keeps its place in box fractions): the whole packing dilates, not only the layer at the
   periodic boundary. Velocities are not changed (as fix deform's remap x), so the Lees-Edwards
   velocity shift of fix deform ... remap v is along the shear direction only. The fix keeps no
   state of its own: a restart continues it from the box the file holds.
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
  void end_of_step() override;
  double compute_vector(int) override;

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
  double last_rate[3];    // strain rate of each length on the last step (output)
};

}    // namespace LAMMPS_NS

#endif
#endif
