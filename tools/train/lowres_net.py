"""The Low-Res Net (paper section III-B, DESIGN.md "Low-Res Net").

A ResNet encoder (7x7 stride-2 stem, max pool, residual basic blocks down to 1/16)
and an FCN-style decoder with exactly two stride-2 transposed convolutions that
brings the result to 1/8 of the input: 320x240 RGB in, 40x30 x 14 class
probabilities out.

Why the encoder stops at 1/16: 240 / 32 = 7.5, so a 1/32 level cannot be
upsampled twice back to exactly 30 rows without cropping, and the engine's op set
has no Slice/Pad. Both transposed convolutions therefore go from 1/16 to 1/8:
  * the feature path: ConvTranspose(C16 -> C8) added to the 1/8 features (skip),
    then a 1x1 score convolution on the fused 1/8 features;
  * the score path (FCN-16s): a 1x1 score convolution on the 1/16 features,
    ConvTranspose(14 -> 14) to 1/8, added to the 1/8 scores.
Softmax over the class axis gives the probabilities.

The exported graph uses only Conv, BatchNormalization, Relu, MaxPool, Add,
ConvTranspose and Softmax (see export_onnx.py, which checks it).
"""
import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

NUM_CLASSES = 14
# Input normalisation (ImageNet statistics), part of the engine contract.
MEAN = (0.485, 0.456, 0.406)
STD = (0.229, 0.224, 0.225)

# Named architectures. widths: stem and the three stages (1/4, 1/8, 1/16);
# blocks: basic blocks per stage.
ARCHITECTURES = {
    # The shipped model for lavapipe (CPU Vulkan).
    "small": {"stem": 24, "widths": (32, 64, 128), "blocks": (1, 1, 2)},
    # A larger variant for GPUs.
    "large": {"stem": 64, "widths": (64, 128, 256), "blocks": (2, 2, 3)},
    # Tiny, for unit tests.
    "tiny": {"stem": 8, "widths": (8, 16, 16), "blocks": (1, 1, 1)},
}


def conv_bn(cin, cout, k, stride):
    """Conv (no bias) + BatchNorm; the exporter folds the BN into the conv."""
    return nn.Sequential(
        nn.Conv2d(cin, cout, k, stride=stride, padding=k // 2, bias=False),
        nn.BatchNorm2d(cout))


class BasicBlock(nn.Module):
    """ResNet basic block: two 3x3 convs and an identity (or 1x1 projection) shortcut."""

    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1 = conv_bn(cin, cout, 3, stride)
        self.conv2 = conv_bn(cout, cout, 3, 1)
        self.shortcut = None
        if stride != 1 or cin != cout:
            self.shortcut = conv_bn(cin, cout, 1, stride)

    def forward(self, x):
        y = F.relu(self.conv1(x))
        y = self.conv2(y)
        s = x if self.shortcut is None else self.shortcut(x)
        return F.relu(y + s)


def stage(cin, cout, blocks, stride):
    layers = [BasicBlock(cin, cout, stride)]
    layers += [BasicBlock(cout, cout, 1) for _ in range(blocks - 1)]
    return nn.Sequential(*layers)


class LowResNet(nn.Module):
    def __init__(self, stem=24, widths=(32, 64, 128), blocks=(1, 1, 2),
                 num_classes=NUM_CLASSES):
        super().__init__()
        c4, c8, c16 = widths
        self.stem = conv_bn(3, stem, 7, 2)                       # 1/2
        self.pool = nn.MaxPool2d(3, stride=2, padding=1)          # 1/4
        self.stage4 = stage(stem, c4, blocks[0], 1)               # 1/4
        self.stage8 = stage(c4, c8, blocks[1], 2)                 # 1/8
        self.stage16 = stage(c8, c16, blocks[2], 2)               # 1/16
        # Feature path: 1/16 -> 1/8, added to the 1/8 features (FCN skip).
        self.up_features = nn.ConvTranspose2d(c16, c8, 4, stride=2, padding=1, bias=False)
        self.up_bn = nn.BatchNorm2d(c8)
        self.score8 = nn.Conv2d(c8, num_classes, 1)
        # Score path: 1/16 scores -> 1/8, added to the 1/8 scores (FCN-16s).
        self.score16 = nn.Conv2d(c16, num_classes, 1)
        self.up_scores = nn.ConvTranspose2d(num_classes, num_classes, 4, stride=2,
                                            padding=1, bias=False)
        self._init_weights()

    def _init_weights(self):
        for m in self.modules():
            if isinstance(m, nn.Conv2d):
                nn.init.kaiming_normal_(m.weight, mode="fan_out", nonlinearity="relu")
                if m.bias is not None:
                    nn.init.zeros_(m.bias)
            elif isinstance(m, nn.BatchNorm2d):
                nn.init.ones_(m.weight)
                nn.init.zeros_(m.bias)
        # Zero-init the last BN of each residual branch (blocks start as identity).
        for m in self.modules():
            if isinstance(m, BasicBlock):
                nn.init.zeros_(m.conv2[1].weight)
        # Score upsampling starts as bilinear interpolation, as FCN does.
        with torch.no_grad():
            self.up_scores.weight.copy_(bilinear_kernel(self.up_scores.weight.shape[0], 4))
        nn.init.normal_(self.score8.weight, std=0.01)
        nn.init.normal_(self.score16.weight, std=0.01)

    def logits(self, x):
        x = self.pool(F.relu(self.stem(x)))
        f4 = self.stage4(x)
        f8 = self.stage8(f4)
        f16 = self.stage16(f8)
        fused8 = F.relu(f8 + self.up_bn(self.up_features(f16)))
        return self.score8(fused8) + self.up_scores(self.score16(f16))

    def forward(self, x):
        return F.softmax(self.logits(x), dim=1)


def bilinear_kernel(channels, k):
    """Per-channel bilinear upsampling weights for a ConvTranspose of kernel k."""
    factor = (k + 1) // 2
    centre = factor - 1 if k % 2 == 1 else factor - 0.5
    r = torch.arange(k, dtype=torch.float32)
    f1 = 1 - (r - centre).abs() / factor
    filt = f1[:, None] * f1[None, :]
    w = torch.zeros(channels, channels, k, k)
    for c in range(channels):
        w[c, c] = filt
    return w


def build(arch):
    return LowResNet(**ARCHITECTURES[arch])


def normalise(rgb_u8):
    """uint8 RGB batch [N, H, W, 3] (numpy or tensor) -> float NCHW network input."""
    # contiguous(): a channels-last input crashes (heap corruption) in the backward of
    # Debian torch 1.13 on CPU.
    x = torch.as_tensor(np.array(rgb_u8)).permute(0, 3, 1, 2).contiguous().float().div_(255.0)
    mean = torch.tensor(MEAN).view(1, 3, 1, 1)
    std = torch.tensor(STD).view(1, 3, 1, 1)
    return (x - mean) / std
