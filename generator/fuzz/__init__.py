"""libFuzzer harness for the CyberSim DLL entry point (``fuzz_stream.c``) and its runner (``run.py``)."""
