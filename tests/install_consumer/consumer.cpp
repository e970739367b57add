// Plans a mission given as XML text with the installed library and prints the
// travel time: a uniform eastward current of 0.1 helps a vehicle of speed 1
// over 10 length units, so the time is 10 / 1.1.
#include <cmath>
#include <cstdio>

#include "auvplan/auvplan.hpp"

int main() {
  const auvplan::Mission mission = auvplan::parse_mission(R"(<mission name="consumer">
  <region xmin="0" xmax="10" ymin="-2" ymax="2"/>
  <start x="0" y="0"/>
  <goal x="10" y="0"/>
  <grid sectors="2" spacing="1"/>
  <vehicle speed="1"/>
  <current model="uniform" u="0.1"/>
</mission>)", "consumer.xml");
  const auvplan::Planner planner(mission);
  const auvplan::PlanResult result = planner.plan();
  std::printf("auvplan %s: travel time %.9f\n", auvplan::version_string, result.travel_time);
  return result.status == auvplan::SearchStatus::ok && std::abs(result.travel_time - 10.0 / 1.1) < 1e-6 ? 0 : 1;
}
