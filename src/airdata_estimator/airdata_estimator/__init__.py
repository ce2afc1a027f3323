"""airdata_estimator: moving-horizon estimation of wind and aerodynamic coefficients."""
import logging

LOGGER_NAME = "airdata_estimator"  # the core's messages (e.g. codegen's "compiling ... once")


def route_messages(handler: logging.Handler) -> None:
    """Show the core's INFO and higher messages through ``handler`` (the CLI: stderr; the
    node: its ROS logger) instead of Python's root logger; once per kind of handler."""
    log = logging.getLogger(LOGGER_NAME)
    if not any(type(h) is type(handler) for h in log.handlers):
        log.addHandler(handler)
    log.setLevel(logging.INFO)
    log.propagate = False
