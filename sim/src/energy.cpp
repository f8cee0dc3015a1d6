// Room: energy (see energy.hpp).
#include "energy.hpp"

#include "events.hpp"
#include "flight.hpp"

#include <algorithm>
#include <cmath>

namespace autodrone::sim {

double hover_power_w(double mass_kg) {
  constexpr double rho = 1.204, zeta = 0.0064, rotors = 6;
  return mass_kg * std::sqrt(mass_kg) * std::sqrt(kGravity * kGravity * kGravity / (2 * rho * zeta * rotors));
}

double climb_power_w(double mass_kg, double rate) { return hover_power_w(mass_kg) + mass_kg * kGravity * rate / 0.7; }

double flight_wh(const ScenarioDef& sc, double distance, double m) {
  const double v = sc.drone.cruise_speed;
  const double stops = distance / (0.8 * sc.perception_radius);
  return hover_power_w(m) * (distance / v + stops * (sc.perception_time + v / sc.drone.acceleration)) / 3600;
}

double round_trip_wh(const ScenarioDef& sc, double distance_m, double payload) {
  const double detour = 1.4, alt = sc.layers.back();
  const double loaded = sc.drone.empty_mass + payload, empty = sc.drone.empty_mass;
  const double t_climb = alt / sc.drone.climb_rate, t_descent = alt / sc.drone.descent_rate;
  const double wh = flight_wh(sc, detour * distance_m, loaded) + flight_wh(sc, detour * distance_m, empty) +
                    (climb_power_w(loaded, sc.drone.climb_rate) * t_climb + climb_power_w(empty, sc.drone.climb_rate) * t_climb +
                     hover_power_w(loaded) * (t_descent + 2.0) + hover_power_w(empty) * t_descent) / 3600.0;
  return wh * 1.1 + 0.05 * sc.drone.battery_wh;
}

double rest_of_mission_wh(const ScenarioDef& sc, double out_m, double back_m, double loaded, double altitude) {
  const double alt = altitude;
  return flight_wh(sc, out_m, loaded) + flight_wh(sc, back_m, sc.drone.empty_mass) +
         (hover_power_w(loaded) * (alt / sc.drone.descent_rate + 2.0) + climb_power_w(sc.drone.empty_mass, sc.drone.climb_rate) * alt / sc.drone.climb_rate +
          hover_power_w(sc.drone.empty_mass) * alt / sc.drone.descent_rate) / 3600;
}

double generous_mission_wh(const ScenarioDef& sc, double to_goal_m, double goal_to_home_m, double loaded) {
  return flight_wh(sc, 3 * to_goal_m, loaded) + flight_wh(sc, 3 * goal_to_home_m, sc.drone.empty_mass) +
         (climb_power_w(loaded, sc.drone.climb_rate) * 2 * sc.layers.back() / sc.drone.climb_rate) / 3600;
}

void drain(const ScenarioDef& sc, State& st, Drone& d) {
  double w = 0;
  switch (d.view.phase) {
    case Phase::takeoff: case Phase::climb: w = climb_power_w(mass(sc, d), sc.drone.climb_rate); break;
    case Phase::perceive: case Phase::cruise: case Phase::deliver: case Phase::descend: case Phase::land: w = hover_power_w(mass(sc, d)); break;
    case Phase::charging:
      if (!d.on_charger) return;  // waiting for a free charger
      d.view.battery_wh = std::min(sc.drone.battery_wh, d.view.battery_wh + sc.drone.charge_w * st.dt / 3600);
      if (d.view.battery_wh >= sc.drone.battery_wh) { emit(st, EventType::charged, d.view.id, "", "", d.view.position); start_phase(st, d, Phase::idle, 0); }
      return;
    default: return;
  }
  d.view.battery_wh -= w * st.dt / 3600;
  d.busy_time += st.dt;
  if (d.view.battery_wh <= 0) { d.view.battery_wh = 0; fail(st, d, "battery empty"); }
}

}  // namespace autodrone::sim
