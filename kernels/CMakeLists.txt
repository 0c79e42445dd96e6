# The recognition math (symbolizer, HMM forward/selection, Baum-Welch) with CPU and CUDA twins
# arrives with issues 4 and 5; nothing is built here yet.
