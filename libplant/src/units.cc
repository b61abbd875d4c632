#include "propsense/plant/units.h"

namespace propsense::plant {

double KnotsToMetresPerSecond(double knots) { return knots * kMetresPerSecondPerKnot; }
double MetresPerSecondToKnots(double metres_per_second) {
  return metres_per_second / kMetresPerSecondPerKnot;
}
double RpmToRps(double rpm) { return rpm / 60.0; }
double RpsToRpm(double rps) { return rps * 60.0; }
double DegreesToRadians(double degrees) { return degrees * kPi / 180.0; }
double RadiansToDegrees(double radians) { return radians * 180.0 / kPi; }

}  // namespace propsense::plant
