"""Your own navigator in a shipped world, one episode, recorded (`rerun notebook.rrd` shows it)."""
import bulletnav


class Straight:  # the Navigator protocol (docs/spec.md 7): reset per episode, decide per step
    robot_kind, label = "point", "straight to the goal"

    def reset(self, task): ...
    def decide(self, obs): return obs.pose.theta + obs.goal_bearing  # a world direction [rad]


world = bulletnav.load_world("sim-1-scatter")
result = bulletnav.run_episode(world, task=1, navigator=Straight(), record="notebook.rrd",
                               config=bulletnav.EpisodeOptions(robot="point", sonar="ideal"))
print(result.outcome, result.steps, "steps", f"{result.path_length:.2f} m", "hit", result.hit)
