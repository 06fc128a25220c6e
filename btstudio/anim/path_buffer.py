"""Support points of the path each fish's snout travelled, in one ring buffer per fish.

Thesis §4.4.1: the first support point is always the current head position; the others
are laid down along the travelled distance at a fixed spacing (half the shortest bone)
and points beyond the tail are dropped. Here every fish has ``capacity`` slots in a
ring; ``newest`` is the slot of the latest stored point and ``count`` how many are in
use. :meth:`logical` returns the path head-first, coordinate-major (3, fish, m).

A new fish (or one that was teleported) gets a straight "virtual past" behind it
along ``-forward``: that is the graceful start from rest - the body lies straight and
the curve bender has a path to follow from the first frame, with no switch-over jump
when the fish starts to move.
"""

from __future__ import annotations

import numpy as np

from btstudio.anim.vec import einsum


class PathBuffer:
    """Ring buffers of travelled-path support points for ``n`` fish."""

    def __init__(self, capacity: int) -> None:
        self.capacity = capacity
        self.ring = np.zeros((0, capacity, 3))
        self.newest = np.zeros(0, dtype=np.int64)
        self.count = np.zeros(0, dtype=np.int64)
        self.spacing = np.zeros(0)

    def add(self, heads: np.ndarray, forwards: np.ndarray, spacing: np.ndarray) -> None:
        """Append fish with straight virtual pasts behind ``heads`` (n, 3)."""
        n = heads.shape[0]
        self.ring = np.concatenate([self.ring, np.zeros((n, self.capacity, 3))])
        self.newest = np.concatenate([self.newest, np.zeros(n, dtype=np.int64)])
        self.count = np.concatenate([self.count, np.zeros(n, dtype=np.int64)])
        self.spacing = np.concatenate([self.spacing, spacing])
        self.reseed(np.arange(self.ring.shape[0] - n, self.ring.shape[0]), heads, forwards)

    def reseed(self, idx: np.ndarray, heads: np.ndarray, forwards: np.ndarray) -> None:
        """Replace the paths of fish ``idx`` by straight lines behind ``heads``."""
        # slot s holds the point (capacity - s) spacings behind the head: newest is last
        back = (self.capacity - np.arange(self.capacity))[None, :, None].astype(float)
        step = self.spacing[idx][:, None, None]
        self.ring[idx] = heads[:, None, :] - forwards[:, None, :] * back * step
        self.newest[idx] = self.capacity - 1
        self.count[idx] = self.capacity

    def remove(self, keep: np.ndarray) -> None:
        self.ring = self.ring[keep]
        self.newest = self.newest[keep]
        self.count = self.count[keep]
        self.spacing = self.spacing[keep]

    def push(self, heads: np.ndarray) -> None:
        """Store support points on the way from the newest point to ``heads``.

        Points go every ``spacing`` along the straight line between them, so a fast fish
        that moved several spacings in one frame gets all of them; after a jump longer
        than the whole buffer only the points nearest the head are kept.
        """
        n = heads.shape[0]
        if n == 0:
            return
        rows = np.arange(n)
        last = self.ring[rows, self.newest]
        delta = heads - last
        dist = np.sqrt(einsum("ij,ij->i", delta, delta))
        wanted = np.floor(dist / self.spacing).astype(np.int64)
        inserts = np.minimum(wanted, self.capacity)
        most = int(inserts.max())
        if most == 0:
            return
        movers = np.nonzero(inserts)[0]
        m = np.arange(1, most + 1)
        mask = m[None, :] <= inserts[movers, None]
        first = (wanted - inserts)[movers, None]  # spacings skipped after a long jump
        frac = ((m[None, :] + first) * self.spacing[movers, None]) / dist[movers, None]
        points = last[movers, None, :] + frac[:, :, None] * delta[movers, None, :]
        slots = (self.newest[movers, None] + m[None, :]) % self.capacity
        fish = np.broadcast_to(movers[:, None], mask.shape)
        self.ring[fish[mask], slots[mask]] = points[mask]
        self.newest = (self.newest + inserts) % self.capacity
        self.count = np.minimum(self.count + inserts, self.capacity)

    def logical(self, heads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The path head-first: points (3, fish, m) and vertex counts (fish,).

        Vertex 0 is the head; vertices ``1..count`` are the stored points, newest first;
        ``m`` is the largest vertex count. Entries past a fish's own count repeat its
        oldest point, so they are finite and add no length.
        """
        counts = self.count + 1
        n = heads.shape[0]
        m = int(counts.max(initial=1))
        k = np.minimum(np.arange(m - 1)[None, :], self.count[:, None] - 1)
        slots = (self.newest[:, None] - k) % self.capacity
        flat = self.ring.reshape(n * self.capacity, 3)
        path = np.empty((3, n, m))
        path[:, :, 0] = heads.T
        gathered = np.take(flat, slots + (np.arange(n) * self.capacity)[:, None], axis=0)
        path[:, :, 1:] = gathered.transpose(2, 0, 1)
        return path, counts

    def trim(self, keep_vertices: np.ndarray) -> None:
        """Drop support points beyond ``keep_vertices`` (per fish, counting the head)."""
        self.count = np.clip(keep_vertices - 1, 1, self.count)
