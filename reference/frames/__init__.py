"""Part I of the report: elastic-plastic limit analysis of planar frames (after Wang, Harrison)."""

from reference.frames.analysis import FrameResult, Hinge, analyse
from reference.frames.frame import Frame, Load, Member, Node, Support

__all__ = ["Frame", "FrameResult", "Hinge", "Load", "Member", "Node", "Support", "analyse"]
