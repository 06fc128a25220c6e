"""The shipped trees: canonical bytes, the species' trees share subtrees, and each
species' tree is the thesis tree (``community_fish``) minus only the branches its
species can never take - the default aquarium's behaviour is as rich as in one file."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from btstudio.doc.tree_data import NodeData
from btstudio.doc.tree_file import dump_tree, load_expanded_tree, load_tree, resolve_file
from btstudio.engine.node_types import make_registry
from btstudio.fish.species import load_species_dir

ROOT = Path(__file__).resolve().parents[2]
TREES = ROOT / "trees"
REGISTRY = make_registry()
SHIPPED = sorted(TREES.rglob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[str(p.relative_to(TREES)) for p in SHIPPED])
def test_every_shipped_tree_is_in_the_savers_canonical_form(path: Path) -> None:
    assert dump_tree(load_tree(path, REGISTRY)) == path.read_text(encoding="utf-8")


def test_species_run_their_own_trees_which_share_subtrees() -> None:
    species = load_species_dir(ROOT / "species")
    trees = {sp.tree for sp in species.values()}
    assert trees == {"schooling_fish", "territorial_fish", "peaceful_fish"}
    shared: dict[str, set[str]] = {}
    for name in trees:
        resolved = resolve_file(TREES / f"{name}.yaml", REGISTRY)
        assert resolved.problems == []
        for file in resolved.files:
            shared.setdefault(Path(file).name, set()).add(name)
    assert {f for f, users in shared.items() if len(users) == 3} == {
        "flee.yaml",
        "feed.yaml",
        "rest.yaml",
        "keep_depth.yaml",
        "roam.yaml",
    }


def _shape(node: NodeData) -> Any:
    """A node as the run sees it, SubTree wrappers and id prefixes left out."""
    if node.type == "SubTree":
        return _shape(node.children[0])
    return (
        node.id.rsplit("/", 1)[-1],
        node.type,
        node.name,
        node.params,
        [_shape(c) for c in node.children],
    )


def _thesis_without(drop: set[str]) -> Any:
    full = load_tree(TREES / "community_fish.yaml", REGISTRY)
    for node in full.nodes():
        node.children = [c for c in node.children if c.id not in drop]
        if node.id == "roam" and len(node.children) == 1:
            node.__dict__.update(node.children[0].clone().__dict__)  # a one-child selector
    return _shape(full.root)


@pytest.mark.parametrize(
    ("tree", "drop"),
    [
        ("schooling_fish", {"fight", "courtship", "go_home"}),  # only rams hold territories
        ("territorial_fish", {"lost_school", "school_roam"}),  # only tetras school
        ("peaceful_fish", {"fight", "courtship", "go_home", "lost_school", "school_roam"}),
    ],
)
def test_each_species_tree_is_the_thesis_tree_minus_what_its_fish_never_do(
    tree: str, drop: set[str]
) -> None:
    expanded = load_expanded_tree(TREES / f"{tree}.yaml", REGISTRY)
    assert _shape(expanded.root) == _thesis_without(drop)
    full = load_tree(TREES / "community_fish.yaml", REGISTRY)
    assert all(full.steering[name] == value for name, value in expanded.steering.items())
