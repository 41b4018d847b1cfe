# tests for segmentation
