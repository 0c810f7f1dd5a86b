//! Bad input is an error naming the problem.
