"""The compiled composite interpreter's kernel (numba): Sequence, PrioritySelector and
resolved SubTree walked over a tree's preorder tables, with an explicit stack.

:func:`step` runs until it needs Python - a leaf or a node type it does not compile
(its quiet closure), or an abort - and returns that request; Python answers it (the
statuses into the work buffer) and calls :func:`step` again to resume. The rules are
those of :mod:`btstudio.bt.quiet` (``_sequence``, ``_priority``, ``_subtree``,
``booked``, ``in_order``), per agent; ``tests/bt/test_bt_quiet.py`` holds the three
paths equal. Layouts (tables, frames, the work buffer) are :mod:`btstudio.bt.compiled`'s.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# node kinds (column KIND of the table)
PY, PLAIN, SEQ, PRI, SUB = 0, 1, 2, 3, 4
# table: W columns per node, then the child lists
W = 8
T_KIND, T_NK, T_KID0, T_ROWA, T_ROWB, T_RESUME = 0, 1, 2, 3, 4, 5
# work header: stack pointer, arena top, arena base, statuses base, arena size, frames
H = 8
WK_SP, WK_TOP, WK_AR, WK_ST, WK_SIZE, WK_FRAMES = 0, 1, 2, 3, 4, 5
# one frame: F ints
F = 12
F_NODE, F_N, F_A, F_K, F_SEG, F_M, F_CA, F_PHASE, F_BASE, F_ALIVE = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9
# requests (the first entry of what step returns)
DONE, TICK, UPDATE, ABORT, OVERFLOW = 0, 1, 2, 3, -1
SUCCESS, FAILED, RUNNING = 1, 2, 3
TIME_EPSILON = 1e-9


@njit(cache=True, nogil=True)
def step(  # noqa: PLR0912, PLR0915 - one interpreter loop, kept in one place
    tab: np.ndarray,
    every: np.ndarray,
    ints: np.ndarray,
    floats: np.ndarray,
    running: np.ndarray,
    node_status: np.ndarray,
    work: np.ndarray,
    time: float,
    node: int,
    count: int,
) -> tuple[int, int, int, int]:
    """Enter ``node`` for the ``count`` agents at the arena's top (``node`` >= 0), or
    resume after a request (``node`` < 0). Returns ``(request, node, offset, count)``:
    DONE (the entered node's statuses at the statuses base + offset), TICK / UPDATE a
    node's quiet closure / a plain leaf's update for the agents at the arena base +
    offset (statuses go to the statuses base + offset), ABORT a node for those agents,
    OVERFLOW if the buffers are too small (they are sized so that it cannot happen)."""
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
            work[f + F_ALIVE] = n
            ps, pr, pa, pp = ar + seg, ar + seg + n, ar + seg + 2 * n, ar + seg + 3 * n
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
                resume = tab[b + T_RESUME]
                interval = every[i]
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
            else:  # SUB: its one child, every agent
                for j in range(n):
                    work[ps + j] = 0
                    work[pa + j] = 1
        else:
            seg = work[f + F_SEG]
            ps, pr, pa, pp = ar + seg, ar + seg + n, ar + seg + 2 * n, ar + seg + 3 * n
            k = work[f + F_K]
            ca = work[f + F_CA]
            if work[f + F_PHASE] == 0:  # child k returned for the m agents at ca
                m = work[f + F_M]
                c = tab[kid0 + k]
                if tab[c * W + T_KIND] == PLAIN:  # a plain leaf's rows
                    for x in range(m):
                        agent = work[ar + ca + x]
                        s = work[st + ca + x]
                        running[c, agent] = s == RUNNING
                        node_status[c, agent] = s
                alive = work[f + F_ALIVE]
                if kind == SUB:
                    for x in range(m):
                        work[st + a + x] = work[st + ca + x]
                    alive = 0
                else:
                    go_on = SUCCESS if kind == SEQ else FAILED
                    pos = ar + seg + 4 * n
                    for x in range(m):
                        s = work[st + ca + x]
                        if s != go_on:
                            j = work[pos + x]
                            work[st + a + j] = s
                            work[pa + j] = 0
                            alive -= 1
                            if s == RUNNING:
                                work[pr + j] = k
                work[f + F_ALIVE] = alive
                k += 1
            top = ca
        if work[f + F_PHASE] == 0:
            # the next child that some agent reaches
            if work[f + F_ALIVE] > 0:
                if top + n > size:
                    return OVERFLOW, i, 0, 0
                pos = ar + seg + 4 * n
                while k < nk:
                    m = 0
                    for j in range(n):
                        if work[pa + j] and work[ps + j] <= k:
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
                    work[WK_SP] = sp
                    work[WK_TOP] = top
                    return (UPDATE if child_kind == PLAIN else TICK), c, ca, m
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
