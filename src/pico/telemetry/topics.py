"""Names shared by the writer and the reader of a recording: topics, frames, entity ids, metadata.

Frames (a tree, as Foxglove's 3D panel needs one):

    world ── map ── odom ── base_link      the robot as it believes it is
      └───── truth                         the simulator's true pose (simulated runs only)

``world`` is the simulator's world frame; ``map`` is where the robot's own
estimate lives, starting at the start pose (so world -> map is the start
pose); ``odom`` is the wheel odometry frame, map -> odom is the correction
the estimate makes to odometry (identity without an estimator); the laser
sits at the origin of ``base_link``. A real run has no ``world``: ``map`` is
the root.
"""

from __future__ import annotations

# Frames
WORLD = "world"
MAP = "map"
ODOM = "odom"
BASE = "base_link"
TRUTH = "truth"

# Topics (schema in brackets)
SCAN = "/scan"  # foxglove.LaserScan, frame base_link
TF = "/tf"  # foxglove.FrameTransforms: world->map, map->odom, odom->base_link, world->truth
POSE_ESTIMATE = "/pose/estimate"  # foxglove.PosesInFrame (one pose), frame map
POSE_TRUTH = "/pose/truth"  # foxglove.PosesInFrame (one pose), frame world
PLAN = "/plan"  # foxglove.PosesInFrame: the planned path, frame map
PERCEPTION = "/perception"  # foxglove.SceneUpdate: segments, nodes, doors, space; frame base_link
WORLD_SCENE = "/world"  # foxglove.SceneUpdate: walls and doors of the simulated world, frame world
ROBOT_SCENE = "/robot"  # foxglove.SceneUpdate: PICO's footprint, frames base_link and truth
MAP_GRID = "/map"  # foxglove.Grid: the robot's occupancy map, frame map
LOG = "/log"  # foxglove.Log: the run's log records
COMMAND = "/cmd_vel"  # JSON {vx, vy, va}: what left the guard for the base
INTENT = "/intent"  # JSON {kind, ...}: what the task manager asked for
STATE = "/state"  # JSON {state}: the task manager's state, on change

# SceneUpdate entity ids (the reader finds detections by these)
ENTITY_SEGMENTS = "segments"
ENTITY_NODES = "nodes"
ENTITY_DOORS = "doors"
ENTITY_SPACE = "space"
ENTITY_WALLS = "walls"
ENTITY_WORLD_DOORS = "world_doors"

# Metadata records written into the MCAP file
META_RUN = "pico.run"  # what was run: world, strategy, seed, attempt, source
META_WORLD = "pico.world"  # the simulated world, exactly (walls, doors, start, finish) as JSON
META_RESULT = "pico.result"  # the attempt report, written when the run ends
