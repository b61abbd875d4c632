#pragma once
// Unit conversions used at I/O boundaries. Inside the library everything is SI and radians.
namespace propsense::plant {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kGravity_mps2 = 9.81;                  // as in Holtrop & Mennen (1982)
inline constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;  // 1 kn = 1852 m/h (exact)

double KnotsToMetresPerSecond(double knots);
double MetresPerSecondToKnots(double metres_per_second);
double RpmToRps(double rpm);
double RpsToRpm(double rps);
double DegreesToRadians(double degrees);
double RadiansToDegrees(double radians);

}  // namespace propsense::plant
