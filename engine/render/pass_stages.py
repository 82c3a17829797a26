"""The Renderer's passes by stage, and the bookkeeping that adds, removes, replaces and
finds one: the render side's counterpart of ``engine.schedule.SystemList``, so a pass is
swapped through the App the way a system is (``app.add_pass``, ``remove_pass``...).

Plain Python, no GL: a pass holds no GPU object until it first draws, so one can be made
and added before any context exists, and its bookkeeping is tested without one.
"""

from __future__ import annotations

from collections.abc import Iterator

from engine.lookup import label, matches
from engine.render.passes.base import RenderPass

# A pass named by its type, its name, or itself (as engine.schedule.Which names a system).
PassWhich = type | str | RenderPass


class PassStages:
    """Render passes in stages (``pre``, ``scene``, ``surface``, ``transparent``, ``post``,
    ``overlay``; see :mod:`engine.render.passes`), each in drawing order.

    Names are unique across the stages: the renderer reports a failing pass and times one by
    its name, and ``get`` finds one by it, so two passes of one name would be confused.
    """

    def __init__(self, stages: dict[str, list[RenderPass]]) -> None:
        self._stages = {stage: list(passes) for stage, passes in stages.items()}

    def __getitem__(self, stage: str) -> list[RenderPass]:
        return self._stages[self._known(stage)]

    def __iter__(self) -> Iterator[RenderPass]:
        """Every pass, stage by stage, in drawing order."""
        return (p for passes in self._stages.values() for p in passes)

    def __repr__(self) -> str:
        stages = ", ".join(f"{s}: {[p.name for p in ps]}" for s, ps in self._stages.items())
        return f"PassStages({stages})"

    def stage_of(self, which: PassWhich) -> str | None:
        """The stage the pass matching ``which`` is in, or None."""
        return next(
            (s for s, ps in self._stages.items() if any(matches(p, which) for p in ps)), None
        )

    def get(self, which: PassWhich) -> RenderPass | None:
        """The first pass matching ``which`` (a RenderPass type, a name or the pass), or None."""
        return next((p for p in self if matches(p, which)), None)

    def add(
        self, render_pass: RenderPass, stage: str, before: PassWhich | None = None
    ) -> RenderPass:
        """Put ``render_pass`` at the end of ``stage``, or just before the pass matching
        ``before`` in it (a scene pass before ``"sky"``, which draws only where nothing
        else did). TypeError for what is not a RenderPass; ValueError for a stage that
        does not exist, a name already taken, or a ``before`` not in that stage."""
        if not isinstance(render_pass, RenderPass):
            raise TypeError(f"{render_pass!r} is not a RenderPass")
        passes = self[stage]
        taken = self.get(render_pass.name)
        if taken is not None:
            raise ValueError(
                f"a pass named {render_pass.name!r} is already in stage "
                f"{self.stage_of(taken)!r}: give the new one its own name, or replace_pass"
            )
        if before is None:
            passes.append(render_pass)
            return render_pass
        index = next((i for i, p in enumerate(passes) if matches(p, before)), None)
        if index is None:
            raise ValueError(f"no pass {label(before)} in stage {stage!r} to add before")
        passes.insert(index, render_pass)
        return render_pass

    def remove(self, which: PassWhich) -> RenderPass:
        """Take the pass out of its stage; KeyError when there is none."""
        found = self.get(which)
        if found is None:
            raise KeyError(f"no render pass {label(which)} to remove")
        self[self.stage_of(found)].remove(found)
        return found

    def replace(self, render_pass: RenderPass, which: PassWhich | None = None) -> RenderPass:
        """Put ``render_pass`` where the one matching ``which`` (by default, the one of its
        own name) was, and return the one it took out; KeyError when there is none,
        TypeError for what is not a RenderPass, ValueError when its name is another pass's."""
        if not isinstance(render_pass, RenderPass):
            raise TypeError(f"{render_pass!r} is not a RenderPass")
        old = self.get(render_pass.name if which is None else which)
        if old is None:
            raise KeyError(f"no render pass {label(which or render_pass.name)} to replace")
        clash = self.get(render_pass.name)
        if clash is not None and clash is not old:
            raise ValueError(
                f"a pass named {render_pass.name!r} is already in stage {self.stage_of(clash)!r}"
            )
        passes = self[self.stage_of(old)]
        passes[passes.index(old)] = render_pass
        return old

    def _known(self, stage: str) -> str:
        if stage not in self._stages:
            raise ValueError(f"no render stage {stage!r}; the stages are {', '.join(self._stages)}")
        return stage
