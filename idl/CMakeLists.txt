# generated-code target: see the DDS commit
