"""Every kernel signature a run compiles (written by ``python -m
btstudio.cli.kernel_manifest_writer``; read by :mod:`.kernel_warmup`).

``sim``: ``btstudio sim``; ``anim``: what ``--animate`` adds. Entries are (module,
kernel, repr of the numba argument types)."""

# fmt: off
MANIFEST: dict[str, list[tuple[str, str, str]]] = {
    "sim": [
        (
            "btstudio.bt.compiled_kernel",
            "_mix",
            "(uint64,)",
        ),
        (
            "btstudio.bt.compiled_kernel",
            "_uniform",
            "(uint64, uint64, int64, int64)",
        ),
        (
            "btstudio.bt.compiled_kernel",
            "step",
            "(Array(int64, 1, 'C', True, aligned=True), int64[:, ::1], float64[:, ::1], "
            "bool[:, ::1], int64[:, ::1], int64[::1], int64, int64)",
        ),
        (
            "btstudio.engine.metrics_kernels",
            "_norm3",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.engine.metrics_kernels",
            "branch_counts",
            "(int8[:, ::1], int64[::1], Array(int64, 1, 'C', True, aligned=True), int64[::1], "
            "int64, int64[::1])",
        ),
        (
            "btstudio.engine.metrics_kernels",
            "sample_counts",
            "(float64[:, ::1], bool[::1], float64[:, ::1], float64[::1], float64[::1], "
            "float64[::1], float64[::1], int64[::1], float64[::1], float64[::1], float64, "
            "int64[:, ::1], float64[:, ::1], float64[::1], int64[::1], float64[::1], "
            "float64[::1], float64[::1], float64[::1])",
        ),
        (
            "btstudio.fish.kernels",
            "_before",
            "(float64, float64)",
        ),
        (
            "btstudio.fish.kernels",
            "_clip",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.fish.kernels",
            "flow_waypoints",
            "(float64[:, ::1], float64[::1], int64[:, :, :, ::1], int64)",
        ),
        (
            "btstudio.fish.kernels",
            "go_rest_update",
            "(int64[::1], float64[:, ::1], float64[:, ::1], int64[::1], float64[::1], int64[:, "
            ":, :, :, ::1], float64[::1], int64, float64, float64[::1], float64, float64, "
            "float64[:, ::1], float64[::1], int64[::1])",
        ),
        (
            "btstudio.fish.kernels",
            "nearest_others",
            "(float64[:, ::1], int64)",
        ),
        (
            "btstudio.fish.kernels",
            "needs_step",
            "(float64[::1], float64[::1], float64[::1], bool[::1], bool[::1], float64[::1], "
            "float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], "
            "float64[::1], float64[::1], float64)",
        ),
        (
            "btstudio.fish.kernels",
            "rest_approach",
            "(float64[:, ::1], float64[::1], int64[::1], float64[::1], float64[::1], float64, "
            "float64)",
        ),
        (
            "btstudio.fish.kernels",
            "rest_distances",
            "(float64[:, ::1], float64[:, ::1], int64[::1], float64)",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "_active",
            "(int64, float64[::1], float64[::1], float64)",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "_corner_speed",
            "(int64, float64[:, ::1], float64[::1], float64[::1], float64, float64, float64)",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "_in_corner",
            "(int64, float64[:, ::1], float64[::1], float64[::1], float64, float64)",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "_late",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "_mates_within",
            "(int64, float64, int64, float64[:, ::1], int64[::1], int64[::1], int64[::1], "
            "bool[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "_most_needed",
            "(int64[::1], float64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "above_statuses",
            "(int64[::1], float64[::1], float64[::1], float64, bool, int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "avoid_update",
            "(int64[::1], float64[::1], float64, float64, int64[::1], float64[:, ::1], "
            "float64[::1], float64, int64[::1], int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "flag_statuses",
            "(int64[::1], bool[::1], bool, int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "lost_school_statuses",
            "(int64[::1], float64[:, ::1], int64[::1], int64[::1], int64[::1], bool[::1], "
            "float64[::1], float64, float64[::1], bool[::1], int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "outside_band_statuses",
            "(int64[::1], float64[:, ::1], float64, float64[::1], float64[::1], float64, "
            "int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "pause_statuses",
            "(int64[::1], float64[::1], float64[::1], float64, float64[:, ::1], float64[::1], "
            "float64[::1], float64, float64, int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "rest_time_statuses",
            "(int64[::1], float64[::1], float64[::1], float64, int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "rival_statuses",
            "(int64[::1], float64[:, ::1], float64[:, ::1], int64[::1], int64[::1], "
            "int64[::1], int64[::1], float64[::1], float64, int64[::1], int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "timer_statuses",
            "(float64[::1], float64[::1], float64, int64[::1])",
        ),
        (
            "btstudio.fish.leaf_kernels",
            "wait_school_update",
            "(int64[::1], int64[::1], int64[::1], int64[::1], bool[::1], float64[::1], "
            "float64[::1], float64[::1], float64, float64, float64[:, ::1], float64[::1], "
            "float64[::1], float64, float64, float64, float64[::1], int64[::1])",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "_clip",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "_norm3",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "_rival_distance",
            "(int64, int64, float64[:, ::1])",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "_rival_left",
            "(int64, int64, float64, float64[:, ::1], float64[:, ::1], float64[::1])",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "circle_point",
            "(int64, int64, float64, float64[:, ::1], float64[:, ::1], float64[::1], "
            "float64[::1], float64[::1])",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "display_update",
            "(int64[::1], float64[::1], float64, int64[::1], float64[:, ::1], float64[:, ::1], "
            "float64[::1], float64[:, ::1], float64[::1], float64[::1], float64, float64, "
            "float64, float64, float64[::1], int64[::1], float64[::1], float64[:, ::1], "
            "int64[::1])",
        ),
        (
            "btstudio.fish.rivalry_kernels",
            "go_home_update",
            "(int64[::1], float64[:, ::1], float64[:, ::1], float64[::1], float64, float64[:, "
            "::1], int64[::1])",
        ),
        (
            "btstudio.sim.motion_kernels",
            "_first_contact",
            "(float64, float64, float64, float64, float64, float64, float64, float64, float64, "
            "float64)",
        ),
        (
            "btstudio.sim.motion_kernels",
            "integrate_fish",
            "(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, "
            "::1], float64[::1], float64[::1], float64[::1], float64[::1], float64, float64, "
            "float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1])",
        ),
        (
            "btstudio.sim.motion_kernels",
            "project_out",
            "(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[::1], int64[:, ::1], "
            "float64[:, ::1], float64[::1], float64[::1])",
        ),
        (
            "btstudio.sim.radar_kernels",
            "_cell",
            "(float64, float64, float64, int64)",
        ),
        (
            "btstudio.sim.radar_kernels",
            "_grid",
            "(float64[:, ::1], float64)",
        ),
        (
            "btstudio.sim.radar_kernels",
            "_knn",
            "(float64[:, ::1], float64[:, ::1], float64[::1], int64)",
        ),
        (
            "btstudio.sim.radar_kernels",
            "_sift",
            "(float64[::1], int64[::1], Literal[int](0), int64)",
        ),
        (
            "btstudio.sim.radar_kernels",
            "_sift",
            "(float64[::1], int64[::1], int64, Literal[int](0))",
        ),
        (
            "btstudio.sim.radar_kernels",
            "_sift",
            "(float64[::1], int64[::1], int64, int64)",
        ),
        (
            "btstudio.sim.radar_kernels",
            "filtered_lists",
            "(float64[:, ::1], float64[:, ::1], int64[::1], float64[:, ::1], float64[:, ::1], "
            "int64[:, ::1], int64[:, ::1])",
        ),
        (
            "btstudio.sim.radar_kernels",
            "nearest_spheres",
            "(float64[:, ::1], float64[:, ::1], float64, int64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "_sign",
            "(float64,)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "avoidance",
            "(int64, UniTuple(float64, 3), UniTuple(float64, 3), float64, float64, float64, "
            "UniTuple(float64, 5), float64[:, ::1], float64[::1], int64[:, ::1])",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "containment",
            "(UniTuple(float64, 3), UniTuple(float64, 3), float64, float64, float64, "
            "UniTuple(float64, 5), UniTuple(float64, 3), float64, float64, int64, bool)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "dot3",
            "(float64, float64, float64, float64, float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "flee_point",
            "(UniTuple(float64, 3), float64, UniTuple(float64, 3), UniTuple(float64, 3), "
            "float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "flocking",
            "(int64, UniTuple(float64, 3), UniTuple(float64, 3), UniTuple(float64, 6), int64, "
            "int64, float64[:, ::1], float64[:, ::1], int64[::1], float64[::1], float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "level",
            "(float64, float64, float64, UniTuple(float64, 4), float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "norm3",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "normalized",
            "(float64, float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "predicted",
            "(UniTuple(float64, 3), UniTuple(float64, 3), UniTuple(float64, 3), float64, "
            "float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "seek_point",
            "(UniTuple(float64, 3), float64, UniTuple(float64, 3), UniTuple(float64, 3), "
            "float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "steer_to",
            "(float64, float64, float64, UniTuple(float64, 3), float64, float64)",
        ),
        (
            "btstudio.steering.behaviour_kernels",
            "wander",
            "(UniTuple(float64, 3), UniTuple(float64, 5), UniTuple(float64, 3), "
            "UniTuple(float64, 3), UniTuple(float64, 3), float64)",
        ),
        (
            "btstudio.steering.kernels",
            "_group_raw",
            "(int64, int64[::1], int64[::1], int64, float64[:, ::1], float64[:, ::1], bool, "
            "float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[::1], float64[::1], "
            "float64[::1], float64[::1], float64[::1], float64[::1], float64[:, ::1], "
            "float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[::1], "
            "int64[::1], int64[::1], int64[::1], int64[::1], int64[:, ::1], int64[::1], "
            "int64[::1], float64[::1], float64[::1], float64[::1], int64, bool, float64[:, "
            "::1], float64[::1], float64[::1], int64[::1], float64[:, ::1], float64[:, ::1], "
            "int64[:, ::1])",
        ),
        (
            "btstudio.steering.kernels",
            "_truncate",
            "(float64, float64, float64, float64)",
        ),
        (
            "btstudio.steering.kernels",
            "steer_all",
            "(int64[::1], Tuple((int64[::1], int64[::1], int64[::1], int64[:, ::1], int64[:, "
            "::1])), Tuple((float64[::1], float64[::1], float64[::1], float64[::1], float64[:, "
            "::1])), Tuple((float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[::1], "
            "float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], float64[:, "
            "::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], "
            "float64[::1], float64[::1])), Tuple((int64[::1], int64[::1], int64[::1], "
            "int64[::1], int64[:, ::1], int64[::1], int64[::1])), float64[::1], float64[:, :, "
            "::1], float64[::1], float64[:, ::1], bool, Tuple((float64[:, ::1], float64[::1], "
            "float64[::1], float64[:, ::1], float64[:, ::1])), Tuple((int64[::1], int64[:, "
            "::1])), float64[:, :, ::1], bool[:, ::1], float64[:, ::1], bool[:, ::1], "
            "int64[::1], bool[::1])",
        ),
    ],
    "anim": [
        (
            "btstudio.anim.kernels",
            "_advance_spring",
            "(float64[:, ::1], int64, float64[::1], int64, int64, float64, int64, float64[:, "
            ":, :, ::1], float64[:, :, :, ::1], int64)",
        ),
        (
            "btstudio.anim.kernels",
            "_matvec",
            "(float64[:, :, :, ::1], int64, int64, float64[:, ::1], int64, int64, int64, "
            "float64[::1])",
        ),
        (
            "btstudio.anim.kernels",
            "measure_beat",
            "(float64[:, ::1], int64, float64, float64, float64, float64)",
        ),
        (
            "btstudio.anim.kernels",
            "update_frame",
            "(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], bool, "
            "float64, int64[::1], int64[::1], float64[::1], float64[:, ::1], float64[:, ::1], "
            "int64[::1], int64[:, :, ::1], float64[:, :, :, ::1], float64[:, :, :, ::1], "
            "float64[::1], float64[::1], float64[::1], float64[:, ::1], int64[::1], "
            "float64[::1], float64[:, ::1], float64[:, :, ::1], int64[::1], int64[::1], "
            "int64[::1], float64[::1], float64[::1], float64[::1], float64[:, :, ::1], "
            "float64[:, :, ::1], float64[:, :, ::1], float64[:, :, ::1], float64[:, ::1], "
            "float64[::1], float64[::1], float64[:, :, ::1], float64[:, ::1], int64[::1], "
            "float64[:, ::1], float64[::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "_cross_into",
            "(float64, float64, float64, float64, float64, float64, float64[::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "bend",
            "(float64[:, ::1], float64[:, ::1], int64, int64, int64, float64[:, ::1], "
            "float64[:, ::1], float64[:, ::1], int64[:, :, ::1], int64, float64[:, :, ::1], "
            "float64[:, ::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "frames",
            "(float64[:, ::1], int64, float64[:, ::1], float64[:, ::1], int64, bool, "
            "float64[:, ::1], float64[:, ::1], float64[::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "logical_path",
            "(float64[:, :, ::1], int64, int64, int64, int64, float64[:, ::1], float64[:, "
            "::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "push",
            "(float64[:, :, ::1], int64, int64, int64, int64, float64, float64[:, ::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "segment_frames",
            "(float64[:, :, ::1], int64, int64, float64[:, ::1], float64[:, :, ::1], "
            "float64[:, :, ::1], float64[:, :, ::1], float64[::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "stiffen",
            "(float64[:, :, ::1], int64, float64[:, ::1], int64, float64, float64[:, :, ::1], "
            "float64[:, ::1], float64[:, ::1], float64[:, ::1])",
        ),
        (
            "btstudio.anim.path_kernels",
            "subdivide_path",
            "(float64[:, ::1], int64, float64[:, ::1])",
        ),
    ],
}
# fmt: on
