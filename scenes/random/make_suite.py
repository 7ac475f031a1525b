"""Regenerate the shipped suite of 20 seeded cluttered scenes: ``python scenes/random/make_suite.py``."""

from pathlib import Path

from sds_ompl.scene.random_scenes import write_random_scene

HERE = Path(__file__).resolve().parent
OBSTACLE_COUNTS = [8, 12, 16, 20, 30]

if __name__ == "__main__":
    for seed in range(20):
        obstacles = OBSTACLE_COUNTS[seed % len(OBSTACLE_COUNTS)]
        name = f"random_{obstacles:02d}_{seed:03d}"
        write_random_scene(HERE / f"{name}.yaml", seed, obstacles, name)
        print("wrote", name)
