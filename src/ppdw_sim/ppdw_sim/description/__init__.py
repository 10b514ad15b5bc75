"""Genome -> walker description: gene tables and decoding (genome), the joint controllers
(control: oscillators, compliant joints, the Gait every consumer plays), bodies (body), the
paper's families (families) and the bottle kit (bottle), genome files (walker), URDF (urdf).
Pure (no engine); may import experiment/."""
