# tests for experiments are added here
