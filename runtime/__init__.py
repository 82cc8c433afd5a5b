"""Run-time support of the thesis controller: navigation functions (grid, heading choice, hill
detection) and the sismic adapter that runs a chart as a simulator controller."""
