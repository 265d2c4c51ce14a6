"""A use grasp's family of approach directions: the capability map ranks and prunes it."""

from __future__ import annotations

import numpy as np
from nlmanip_motion_ompl.approaches import (
    FAMILY,
    FAMILY_CONE_DEG,
    MAX_UPWARD,
    approach_family,
    family_rest,
)

from nlmanip.geometry import quaternion_from_yaw, rotation_matrix


def test_each_map_direction_brings_the_family_members_nearest_it_within_the_cone() -> None:
    map_directions = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    r = rotation_matrix(quaternion_from_yaw(0.7))
    groups = approach_family(map_directions, r)
    assert len(groups) == 3
    cone = np.cos(np.radians(FAMILY_CONE_DEG))
    seen: set[int] = set()
    for m, group in zip(map_directions, groups, strict=True):
        assert np.allclose(group[0], r.T @ m)  # the map's own direction first
        world = group[1:] @ r.T
        assert (world @ m >= cone - 1e-9).all() and (world[:, 2] <= MAX_UPWARD).all()
        # nearest first, and none nearer another map direction
        assert (np.diff(world @ m) <= 1e-12).all()
        k = next(i for i, d in enumerate(map_directions) if d is m or np.array_equal(d, m))
        assert (np.argmax(world @ map_directions.T, axis=1) == k).all()
        for member in group[1:]:
            index = int(np.argmin(np.linalg.norm(FAMILY - member, axis=1)))
            assert index not in seen
            seen.add(index)


def test_turning_the_object_turns_which_members_a_map_direction_brings() -> None:
    down = np.array([[0.0, 0.0, -1.0]])
    a = approach_family(down, rotation_matrix(quaternion_from_yaw(0.0)))[0][1:]
    b = approach_family(down, rotation_matrix(quaternion_from_yaw(np.pi / 2)))[0][1:]
    assert len(a) and len(b)
    turn = rotation_matrix(quaternion_from_yaw(np.pi / 2))
    # the same world cone, so each member of one is a member of the other, turned
    assert len(a) == len(b)
    assert np.allclose(np.sort(a[:, 2]), np.sort((b @ turn.T)[:, 2]))


def test_level_approaches_keep_members_near_the_table_plane() -> None:
    side = np.array([[1.0, 0.0, -0.3]]) / np.linalg.norm([1.0, 0.0, -0.3])
    group = approach_family(side, np.eye(3), max_steep=0.6)[0]
    assert (np.abs(group[1:, 2]) <= 0.6).all()


def test_the_rest_of_the_family_is_every_member_left_out_nearest_the_map_first() -> None:
    map_directions = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    r = rotation_matrix(quaternion_from_yaw(0.3))
    groups = approach_family(map_directions, r)
    rest = family_rest(map_directions, groups, r)
    members = np.vstack([g[1:] for g in groups])
    # together they are the whole family the table leaves open, each member once
    world_up = (r @ FAMILY.T)[2] <= MAX_UPWARD
    assert len(rest) + len(members) == int(world_up.sum())
    assert not (np.linalg.norm(rest[:, None] - members[None], axis=2) < 1e-9).any()
    assert ((rest @ r.T)[:, 2] <= MAX_UPWARD).all()
    nearness = (rest @ r.T @ map_directions.T).max(axis=1)
    assert (np.diff(nearness) <= 1e-12).all()


def test_the_rest_keeps_a_level_approach_level() -> None:
    side = np.array([[1.0, 0.0, -0.3]]) / np.linalg.norm([1.0, 0.0, -0.3])
    groups = approach_family(side, np.eye(3), max_steep=0.6)
    assert (np.abs(family_rest(side, groups, np.eye(3), max_steep=0.6)[:, 2]) <= 0.6).all()
