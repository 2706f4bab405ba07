# Supervision (fault monitors, safe state) tests.
