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
  const double t_climb = vertical_seconds(alt, sc.drone.climb_rate, sc.drone.acceleration);
  const double t_descent = vertical_seconds(alt, sc.drone.descent_rate, sc.drone.acceleration);
  const double wh = flight_wh(sc, detour * distance_m, loaded) + flight_wh(sc, detour * distance_m, empty) +
                    (climb_power_w(loaded, sc.drone.climb_rate) * t_climb + climb_power_w(empty, sc.drone.climb_rate) * t_climb +
                     hover_power_w(loaded) * (t_descent + 2.0) + hover_power_w(empty) * t_descent) / 3600.0;
  return wh * 1.1 + 0.05 * sc.drone.battery_wh;
}

double rest_of_mission_wh(const ScenarioDef& sc, double out_m, double back_m, double loaded, double altitude) {
  const double a = sc.drone.acceleration;
  const double down = vertical_seconds(altitude, sc.drone.descent_rate, a), up = vertical_seconds(altitude, sc.drone.climb_rate, a);
  return flight_wh(sc, out_m, loaded) + flight_wh(sc, back_m, sc.drone.empty_mass) +
         (hover_power_w(loaded) * (down + 2.0) + climb_power_w(sc.drone.empty_mass, sc.drone.climb_rate) * up + hover_power_w(sc.drone.empty_mass) * down) /
             3600;
}

double generous_mission_wh(const ScenarioDef& sc, double to_goal_m, double goal_to_home_m, double loaded) {
  const double up = vertical_seconds(sc.layers.back(), sc.drone.climb_rate, sc.drone.acceleration);
  return flight_wh(sc, 3 * to_goal_m, loaded) + flight_wh(sc, 3 * goal_to_home_m, sc.drone.empty_mass) +
         (climb_power_w(loaded, sc.drone.climb_rate) * 2 * up) / 3600;
}

double altitude_change_m(const ScenarioDef& sc, double mass_kg, double dz) {
  if (dz == 0) return 0;
  const double t = altitude_change_seconds(sc, dz);
  const double joules_per_m = hover_power_w(mass_kg) / sc.drone.cruise_speed;  // a metre of cruise
  const double joules = hover_power_w(mass_kg) * t + (dz > 0 ? mass_kg * kGravity * dz / 0.7 : 0.0);
  return joules / joules_per_m;
}

void drain(const ScenarioDef& sc, State& st, Drone& d) {
  double w = 0;
  switch (d.view.phase) {
    case Phase::takeoff: case Phase::climb: case Phase::change_layer: case Phase::perceive: case Phase::cruise: case Phase::deliver:
    case Phase::descend: case Phase::land: {
      const double m = mass(sc, d), vz = d.view.vertical_speed;
      w = hover_power_w(m) + (vz > 0 ? m * kGravity * vz / 0.7 : 0.0);
      break;
    }
    case Phase::charging:
      if (!d.on_charger) return;  // waiting for a free charger
      d.view.battery_wh = std::min(sc.drone.battery_wh, d.view.battery_wh + sc.drone.charge_w * st.dt / 3600);
      if (d.view.battery_wh >= sc.drone.battery_wh) { emit(st, EventType::charged, d.view.id, "", "", d.view.position); start_phase(st, d, Phase::idle, 0); }
      return;
    default: return;
  }
  d.view.battery_wh -= w * st.dt / 3600;
  st.counters.energy_wh += w * st.dt / 3600;
  d.busy_time += st.dt;
  if (d.view.battery_wh <= 0) { d.view.battery_wh = 0; fail(st, d, "battery empty"); }
}

}  // namespace autodrone::sim
