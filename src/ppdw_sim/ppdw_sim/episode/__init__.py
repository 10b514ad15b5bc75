"""The engine-neutral episode: the plan (what is commanded when: latency, servo pulses, push), the
trace (what an engine measured per step), the termination rules and integrals as functions of the
trace, and the result arithmetic (outcome). May import experiment/, description/, actuation/."""
