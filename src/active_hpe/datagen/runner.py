"""Generates a dataset into sharded files, resumably: shard k holds poses [k P, (k + 1) P).

A run writes dataset.json first, then each shard as soon as all its poses are in. Rerunning the same
command skips the shards that exist (each is written atomically) and produces exactly the shards an
uninterrupted run would, because pose i depends only on (seed, i) and every backend returns results
in index order.
"""

import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .backends import run_tasks
from .dataset import METADATA_NAME, existing_shards, read_metadata, write_metadata, write_shard

# Metadata keys that may differ between an interrupted run and its resumption.
RESUMABLE_KEYS = ("num_poses",)


@dataclass(frozen=True)
class ShardPlan:
    num_poses: int
    poses_per_shard: int

    def __post_init__(self):
        if self.num_poses < 1 or self.poses_per_shard < 1:
            raise ValueError(f"ShardPlan: num_poses and poses_per_shard must be >= 1, got {self}")

    @property
    def num_shards(self):
        return -(-self.num_poses // self.poses_per_shard)

    def poses(self, shard):
        start = shard * self.poses_per_shard
        return range(start, min(start + self.poses_per_shard, self.num_poses))


def _stale_shards(folder, metadata, plan):
    """Shards of an existing dataset in folder that this plan must write again (ValueError if it cannot resume)."""
    stored = read_metadata(folder)
    differing = sorted(k for k in set(stored) | set(metadata)
                       if k not in RESUMABLE_KEYS and stored.get(k) != metadata.get(k))
    if differing:
        raise ValueError(f"{folder} holds a dataset made with other settings ({', '.join(differing)} differ): "
                         "resume only with the same settings, or write to a new folder")
    before = int(stored["num_poses"])
    if plan.num_poses < before:
        raise ValueError(f"{folder} holds {before} poses; a dataset can be extended, not shortened")
    # Growing a dataset whose last shard was short: that shard now holds more poses.
    return {before // plan.poses_per_shard} if before % plan.poses_per_shard and plan.num_poses > before else set()


class _Progress:
    """tqdm over poses with the view rate; quiet when disabled."""

    def __init__(self, enabled, total, initial, views_per_pose):
        self.views_per_pose = views_per_pose
        self.start, self.done = time.monotonic(), 0
        self.bar = None
        if enabled:
            from tqdm import tqdm
            interactive = sys.stderr.isatty()
            self.bar = tqdm(total=total, initial=initial, unit="pose", dynamic_ncols=interactive,
                            mininterval=0.5 if interactive else 30.0, smoothing=0.05)

    def update(self):
        self.done += 1
        if self.bar is not None:
            rate = self.done * self.views_per_pose / max(time.monotonic() - self.start, 1e-9)
            self.bar.set_postfix_str(f"{rate:.1f} views/s", refresh=False)
            self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def generate(folder, metadata, plan, task_factory, grid, workers=1, backend="local", address=None,
             progress=True, log=print, data_files=None):
    """Runs every pose of the plan whose shard is missing and writes the shards.

    metadata: dataset.json contents (make_metadata); it must match an existing dataset.json in folder.
    data_files: {environment variable: path} of files the tasks read (backends.run_tasks).
    Returns the number of shards written by this call.
    """
    folder = Path(folder)
    metadata = {**metadata, "num_poses": plan.num_poses, "poses_per_shard": plan.poses_per_shard}
    stale = _stale_shards(folder, metadata, plan) if (folder / METADATA_NAME).exists() else set()
    write_metadata(folder, metadata)
    done = set(existing_shards(folder)) & set(range(plan.num_shards)) - stale
    pending = [s for s in range(plan.num_shards) if s not in done]
    indices = [i for s in pending for i in plan.poses(s)]
    if done:
        log(f"resuming: {len(done)} of {plan.num_shards} shards already in {folder}")
    bar = _Progress(progress, plan.num_poses, plan.num_poses - len(indices), grid.num_azimuth * grid.num_elevation)
    written, buffer, shards = 0, [], iter(pending)
    shard = next(shards, None)
    try:
        for record in run_tasks(task_factory, indices, workers, backend, address, data_files):
            expected = plan.poses(shard)[len(buffer)]
            if record.pose_id != expected:
                raise RuntimeError(f"the backend returned pose {record.pose_id} where pose {expected} was due")
            buffer.append(record)
            bar.update()
            if len(buffer) == len(plan.poses(shard)):
                write_shard(folder, shard, buffer, grid)
                written, buffer, shard = written + 1, [], next(shards, None)
    finally:
        bar.close()
    return written
