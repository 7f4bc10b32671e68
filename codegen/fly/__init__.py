"""Flying a vehicle from a companion computer (issue 32): the maker's thrust tables
(``thrust_table``)."""
