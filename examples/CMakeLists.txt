# Example runners are added here, one subdirectory-free executable per runner.
