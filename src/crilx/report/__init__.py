"""The sweep report: Table I, per-task tables, forgetting curve, success bars, replayed images."""

from crilx.report.build import DEFAULT_IDEAL_FALLBACK, NoResultsError, ReportSummary, build_report

__all__ = ["DEFAULT_IDEAL_FALLBACK", "NoResultsError", "ReportSummary", "build_report"]
