// Loads a map, steps the environment and prints what the robot perceives.
#include <cstdio>
#include <wallfollow/env.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/wall_index.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const wallfollow::Map map = wallfollow::LoadMap(argv[1]);
  const wallfollow::WallIndex index(map);
  wallfollow::Env env(index, wallfollow::EnvConfig{});
  env.ResetTo(map.starts.front());
  const wallfollow::StepResult r = env.Step(4);
  std::printf("state %d reward %g\n", r.observation->state(), r.reward);
  return 0;
}
