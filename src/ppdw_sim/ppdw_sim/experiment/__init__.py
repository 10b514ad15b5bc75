"""The experiment: configs (every number from configs/*.yaml, validated), the kit and RC-servo
blocks, and the perturbed conditions of robust fitness. Imports nothing else of ppdw_sim but the
engine registry's names (ppdw_sim.engines)."""
