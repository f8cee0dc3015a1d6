#pragma once
// Room: energy. The power model of a multirotor and what journeys cost, and
// each step's drain and charge of the batteries.
//
// Hover power (Dorling et al. 2017, "Vehicle Routing Problems for Drone
// Delivery", eq. 4): P = m^1.5 sqrt(g^3 / (2 rho zeta h)), air density
// rho = 1.204 kg/m^3, h = 6 rotors with zeta = 0.0064 m^2 of blade disc each
// (their DJI S900 example). Cruise is taken at hover power, as in their model.
// The climb term: rising at vz > 0 adds m g vz / eta, eta = 0.7 (the work
// against gravity at the rotors' efficiency); descending is taken at hover
// power. Vertical flight follows a trapezoidal speed profile (flight.hpp).

#include "state.hpp"

namespace autodrone::sim {

inline constexpr double kGravity = 9.81;  // m/s^2

/// Hover (and cruise) power, W, of a drone of `mass_kg` in all (> 0).
double hover_power_w(double mass_kg);
/// Power while climbing at `rate` m/s, W.
double climb_power_w(double mass_kg, double rate);

/// Energy (Wh) to fly `distance` m at total mass `m` kg, stops included: one
/// about every 0.8 perception radii, each costing the perception time and the
/// time lost braking to a hover and accelerating again (v / a).
double flight_wh(const ScenarioDef& sc, double distance, double m);

/// Energy in Wh for a round trip of `distance_m` each way (straight line) with
/// `payload` kg out: the way lengthened by 1.4 for obstacles, stops, climbs and
/// descents, plus 10 % and 5 % of capacity for what the estimate misses. The
/// dispatcher's range estimate.
double round_trip_wh(const ScenarioDef& sc, double distance_m, double payload);

/// Energy (Wh) the rest of a mission needs at most when the ways are known:
/// `out_m` to the goal at mass `loaded` kg, the descent, drop and climb there
/// from `altitude` m, and `back_m` home empty, with the descent at home.
double rest_of_mission_wh(const ScenarioDef& sc, double out_m, double back_m, double loaded, double altitude);

/// A generous bound of the rest of a mission from straight lines (three times
/// each way, climbs to the top layer): a drone with this much left need not plan.
double generous_mission_wh(const ScenarioDef& sc, double to_goal_m, double goal_to_home_m, double loaded);

/// A change of altitude by dz m (up positive) at total mass `mass_kg`, as the
/// metres of cruise the same energy flies: its time at the climb or descent
/// rate (trapezoidal profile) at hover power, plus the climb term when rising,
/// over the energy of a metre of cruise. Both layer rules count it.
double altitude_change_m(const ScenarioDef& sc, double mass_kg, double dz);

/// Drains one step of the drone's battery (or charges it on a charger):
/// airborne, hover power plus the climb term of its current vz; a drone whose
/// battery runs empty fails.
void drain(const ScenarioDef& sc, State& st, Drone& d);

}  // namespace autodrone::sim
