"""Other codes' runs of the suite's scenes: parameter mappings and converters of their native output."""
