# tests for algorithms are added here
