"""Browser fixtures for the task-flow tests."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def browser_context_args(browser_context_args: dict) -> dict:
    # Playwright's wait_for_function polls with eval(), which the pages' Content-Security-Policy
    # refuses (no 'unsafe-eval'). These tests are about the tasks; test_csp.py turns the bypass off
    # and checks the policy.
    return {**browser_context_args, "bypass_csp": True}
