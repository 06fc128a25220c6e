"""The compiled composite interpreter's kernel (numba): Sequence, PrioritySelector,
RandomSelector, Cooldown and resolved SubTree walked over a tree's preorder tables,
with an explicit stack.

:func:`step` runs until it needs Python - a leaf, a node type it does not compile (its
quiet closure), or an abort - and returns that request; Python answers it (statuses into
the work buffer) and calls :func:`step` again to resume. The rules are those of
:mod:`btstudio.bt.quiet` (``_sequence``, ``_priority``, ``_random``, ``_subtree``, the
Cooldown of :mod:`btstudio.bt.quiet_decorators`, ``booked``, ``in_order``), per agent;
``tests/bt/test_bt_quiet.py`` holds the three paths equal. The layouts (tables, frames,
work buffer) are described in :mod:`btstudio.bt.compiled`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

# node kinds (column KIND of the table); kinds >= SEQ are walked here
PY, PLAIN, HOOK, SEQ, PRI, SUB, COOL, RND = 0, 1, 2, 3, 4, 5, 6, 7
# program: W columns per node, then the child lists, then float parameters (their bits)
W = 8
T_KIND, T_NK, T_KID0, T_ROWA, T_ROWB, T_FLAG, T_FOFF = 0, 1, 2, 3, 4, 5, 6
# work header: stack pointer, arena top, arena base, statuses base, arena size, frames,
# the tick's time (float64 bits), the run's seed (uint64 bits), the uids' row in ``ints``
H = 12
WK_SP, WK_TOP, WK_AR, WK_ST, WK_SIZE, WK_FRAMES, WK_TIME, WK_SEED, WK_UIDS = range(9)
# one frame: F ints
F = 12
F_NODE, F_N, F_A, F_K, F_SEG, F_M, F_CA, F_PHASE, F_BASE, F_ALIVE = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9
# requests (the first entry of what step returns)
DONE, TICK, UPDATE, ABORT, HOOK_NONE, HOOK_ALL, HOOK_SOME, OVERFLOW = 0, 1, 2, 3, 4, 5, 6, -1
SUCCESS, FAILED, RUNNING = 1, 2, 3
TIME_EPSILON = 1e-9
# inner kernels: no Python or C entry points (compiled with the kernel that calls them)
_INNER: dict[str, Any] = {"no_cpython_wrapper": True, "no_cfunc_wrapper": True}
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MUL1 = np.uint64(0xBF58476D1CE4E5B9)
_MUL2 = np.uint64(0x94D049BB133111EB)


@njit(cache=True, nogil=True, **_INNER)
def _mix(x: np.uint64) -> np.uint64:
    """SplitMix64's finaliser, as :mod:`btstudio.bt.random_streams` vectorises it."""
    x = x + _GOLDEN
    x = (x ^ (x >> np.uint64(30))) * _MUL1
    x = (x ^ (x >> np.uint64(27))) * _MUL2
    return x ^ (x >> np.uint64(31))


@njit(cache=True, nogil=True, **_INNER)
def _uniform(seed: np.uint64, uid: np.uint64, node: int, draw: int) -> float:
    """:func:`btstudio.bt.random_streams.uniform` for one agent."""
    key = _mix(seed)
    key = _mix(key ^ uid)
    key = _mix(key ^ np.uint64(node))
    key = _mix(key ^ np.uint64(draw))
    return np.float64(key >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True, nogil=True)
def step(
    tab: np.ndarray,
    ints: np.ndarray,
    floats: np.ndarray,
    running: np.ndarray,
    node_status: np.ndarray,
    work: np.ndarray,
    node: int,
    count: int,
) -> tuple[int, int, int, int]:
    """Enter ``node`` for the ``count`` agents at the arena's top (``node`` >= 0), or
    resume after a request (``node`` < 0). Returns ``(request, node, offset, count)``:
    DONE (the entered node's statuses at the statuses base + offset); TICK / UPDATE /
    HOOK_* a node's quiet closure / a plain leaf's update / a hooked leaf's run (nobody,
    everyone or the flagged agents starting: flags after the agents) for the agents at
    the arena base + offset, their statuses to the statuses base + offset; ABORT a node
    for those agents; OVERFLOW if the buffers are too small (sized so it cannot be)."""
    ftab = tab.view(np.float64)
    time = work.view(np.float64)[WK_TIME]
    seed = np.uint64(work[WK_SEED])
    uids = ints[work[WK_UIDS]]
    ar = work[WK_AR]
    st = work[WK_ST]
    size = work[WK_SIZE]
    frames = work[WK_FRAMES]
    sp = work[WK_SP]
    top = work[WK_TOP]
    entering = False
    if node >= 0:
        if sp >= frames:
            return OVERFLOW, node, 0, 0
        f = H + sp * F
        work[f + F_NODE] = node
        work[f + F_N] = count
        work[f + F_A] = top
        work[f + F_BASE] = 1
        top += count
        sp += 1
        entering = True
    while True:
        f = H + (sp - 1) * F
        i = work[f + F_NODE]
        n = work[f + F_N]
        a = work[f + F_A]
        b = i * W
        kind = tab[b + T_KIND]
        kid0 = tab[b + T_KID0]
        nk = tab[b + T_NK]
        k = 0
        if entering:
            entering = False
            seg = top
            top += 5 * n
            if top > size:
                return OVERFLOW, i, 0, 0
            work[f + F_SEG] = seg
            work[f + F_PHASE] = 0
            ps, pr, pa, pp = ar + seg, ar + seg + n, ar + seg + 2 * n, ar + seg + 3 * n
            alive = n
            if kind == SEQ:
                row = tab[b + T_ROWA]
                for j in range(n):
                    agent = work[ar + a + j]
                    if not running[i, agent]:
                        ints[row, agent] = 0  # reset on start
                    s = ints[row, agent]
                    work[ps + j] = s
                    work[pr + j] = s
                    work[pa + j] = 1
                    work[st + a + j] = SUCCESS
            elif kind == PRI:
                rc, row_p = tab[b + T_ROWA], tab[b + T_ROWB]
                resume = tab[b + T_FLAG]
                interval = ftab[tab[b + T_FOFF]]
                due = time + TIME_EPSILON - interval
                for j in range(n):
                    agent = work[ar + a + j]
                    if not running[i, agent]:
                        ints[rc, agent] = -1  # reset on start
                        floats[row_p, agent] = -np.inf
                    previous = ints[rc, agent]
                    first = 0
                    if resume:
                        first = max(previous, 0)
                    elif interval > 0:
                        if previous >= 0 and floats[row_p, agent] > due:
                            first = previous
                        else:
                            floats[row_p, agent] = time
                    work[ps + j] = first
                    work[pr + j] = -1
                    work[pa + j] = 1
                    work[pp + j] = previous
                    work[st + a + j] = FAILED
            elif kind == RND:  # pick (reset on start) and draw for the starting agents
                row_pick, row_draws = tab[b + T_ROWA], tab[b + T_ROWB]
                cum = tab[b + T_FOFF]
                total = ftab[cum + nk - 1]
                for j in range(n):
                    agent = work[ar + a + j]
                    if not running[i, agent]:
                        draw = ints[row_draws, agent]
                        u = _uniform(seed, np.uint64(uids[agent]), i, draw) * total
                        ints[row_draws, agent] = draw + 1
                        chosen = 0
                        while chosen < nk and ftab[cum + chosen] <= u:
                            chosen += 1
                        ints[row_pick, agent] = min(chosen, nk - 1)
                    work[ps + j] = ints[row_pick, agent]
                    work[pa + j] = 1
            elif kind == COOL:  # only the agents whose cooldown is over reach the child
                row = tab[b + T_ROWA]
                alive = 0
                for j in range(n):
                    ready = floats[row, work[ar + a + j]] <= time
                    work[ps + j] = 0
                    work[pa + j] = ready
                    alive += ready
                    work[st + a + j] = FAILED
            else:  # SUB: its one child, every agent
                for j in range(n):
                    work[ps + j] = 0
                    work[pa + j] = 1
            work[f + F_ALIVE] = alive
        else:
            seg = work[f + F_SEG]
            ps, pr, pa, pp = ar + seg, ar + seg + n, ar + seg + 2 * n, ar + seg + 3 * n
            k = work[f + F_K]
            ca = work[f + F_CA]
            if work[f + F_PHASE] == 0:  # child k returned for the m agents at ca
                m = work[f + F_M]
                c = tab[kid0 + k]
                child_kind = tab[c * W + T_KIND]
                if PLAIN <= child_kind <= HOOK:  # a leaf's rows
                    for x in range(m):
                        agent = work[ar + ca + x]
                        s = work[st + ca + x]
                        running[c, agent] = s == RUNNING
                        node_status[c, agent] = s
                alive = work[f + F_ALIVE]
                pos = ar + seg + 4 * n
                if SEQ <= kind <= PRI:
                    go_on = SUCCESS if kind == SEQ else FAILED
                    for x in range(m):
                        s = work[st + ca + x]
                        if s != go_on:
                            j = work[pos + x]
                            work[st + a + j] = s
                            work[pa + j] = 0
                            alive -= 1
                            if s == RUNNING:
                                work[pr + j] = k
                else:  # SUB, RND, COOL: each agent reaches one child, its status
                    for x in range(m):
                        j = work[pos + x]
                        s = work[st + ca + x]
                        work[st + a + j] = s
                        work[pa + j] = 0
                        if kind == COOL and s != RUNNING:  # finished: the cooldown starts
                            row = tab[b + T_ROWA]
                            period = ftab[tab[b + T_FOFF]]
                            floats[row, work[ar + a + j]] = time + period - TIME_EPSILON
                    alive -= m
                work[f + F_ALIVE] = alive
                k += 1
            top = ca
        if work[f + F_PHASE] == 0:
            # the next child that some agent reaches
            if work[f + F_ALIVE] > 0:
                if top + 2 * n > size:
                    return OVERFLOW, i, 0, 0
                pos = ar + seg + 4 * n
                exact = kind == RND  # a RandomSelector's agents reach their pick only
                while k < nk:
                    m = 0
                    for j in range(n):
                        start = work[ps + j]
                        if work[pa + j] and (start == k if exact else start <= k):
                            work[pos + m] = j
                            work[ar + top + m] = work[ar + a + j]
                            m += 1
                    if m:
                        break
                    k += 1
                if k < nk:
                    ca = top
                    top += m
                    work[f + F_K] = k
                    work[f + F_M] = m
                    work[f + F_CA] = ca
                    c = tab[kid0 + k]
                    child_kind = tab[c * W + T_KIND]
                    if child_kind >= SEQ:
                        if sp >= frames:
                            return OVERFLOW, c, 0, 0
                        g = H + sp * F
                        work[g + F_NODE] = c
                        work[g + F_N] = m
                        work[g + F_A] = ca
                        work[g + F_BASE] = 0
                        sp += 1
                        entering = True
                        continue
                    request = TICK if child_kind == PY else UPDATE
                    if child_kind == HOOK:
                        request = HOOK_NONE
                        if tab[c * W + T_FLAG]:  # the leaf reads who starts
                            starting = 0
                            for x in range(m):
                                fresh = not running[c, work[ar + ca + x]]
                                work[ar + top + x] = fresh
                                starting += fresh
                            if starting == m:
                                request = HOOK_ALL
                            elif starting:
                                request = HOOK_SOME
                    work[WK_SP] = sp
                    work[WK_TOP] = top
                    return request, c, ca, m
            # every child done (or nobody left): the node's own end
            if kind == SEQ:
                row = tab[b + T_ROWA]
                for j in range(n):
                    ints[row, work[ar + a + j]] = work[pr + j]
            if kind == PRI:
                work[f + F_PHASE] = 1
                work[f + F_K] = -1
        if work[f + F_PHASE] == 1:  # PRI: abort the running children left behind
            last = work[f + F_K]
            group = nk
            for j in range(n):
                previous = work[pp + j]
                if previous > last and previous != work[pr + j] and previous < group:
                    group = previous
            if group < nk:
                if top + n > size:
                    return OVERFLOW, i, 0, 0
                ca = top
                m = 0
                for j in range(n):
                    if work[pp + j] == group and work[pr + j] != group:
                        work[ar + ca + m] = work[ar + a + j]
                        m += 1
                top += m
                work[f + F_K] = group
                work[f + F_CA] = ca
                work[WK_SP] = sp
                work[WK_TOP] = top
                return ABORT, tab[kid0 + group], ca, m
            rc = tab[b + T_ROWA]
            for j in range(n):
                ints[rc, work[ar + a + j]] = work[pr + j]
        # booking: the RUNNING row and this tick's statuses
        for j in range(n):
            agent = work[ar + a + j]
            s = work[st + a + j]
            running[i, agent] = s == RUNNING
            node_status[i, agent] = s
        sp -= 1
        if work[f + F_BASE]:
            work[WK_SP] = sp
            work[WK_TOP] = a
            return DONE, i, a, n
        top = seg
